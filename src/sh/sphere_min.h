// SPDX-License-Identifier: MIT
// The minimum over the sphere of SH-represented functions: a dense lat-long grid evaluated
// by the separable (row-wise) transform, then local refinement of the lowest grid points.
//
// Conventions: see sh/coeffs.h. Grid directions are in the SH frame (polar axis +z).
//
// Grid: R = max(48, 3 (lmax + 1)) rows at polar angles pi (r + 1/2) / R and 2R columns at
// azimuths 2 pi (c + 1/2) / (2R), i.e. at least 3 samples per half wavelength of the
// highest degree. Per row the basis is evaluated once at azimuth 0, which gives
// a_m = sum_l c_lm Y_lm(theta, 0) for every m; a point then costs O(lmax):
// f = a_0 + sum_m>0 (a_m cos m phi + a_-m sin m phi). A grid pass is O(lmax^3).
// Refinement: a compass search in the tangent plane from the lowest grid points of each
// channel, step starting at the grid spacing and halved down to 1e-10 rad; it converges
// to the local minimum of the basin the grid point lies in.
//
// Every result is a min over exactly computed values, so it does not depend on the thread
// count.
#pragma once

#include <vector>

#include "core/parallel.h"
#include "core/vec3.h"
#include "sh/coeffs.h"

namespace shbake::sh {

class Basis;

/// Highest lmax for which minima are searched (the grid has ~18 (lmax+1)^2 points).
inline constexpr int kMaxMinimumLmax = 128;

struct SphereMinimum {
  double value = 0.0;
  Vec3 direction;
};

/// Rows of the search grid for lmax.
int minimum_grid_rows(int lmax) noexcept;

/// For each weight vector w (w[l] multiplies band l, w.size() > f.lmax()) and each channel,
/// the minimum of sum_l w[l] f_l over the grid alone: result[k][channel].
/// Throws Error(unsupported) if f.lmax() > kMaxMinimumLmax.
std::vector<std::vector<double>> grid_minima(const ShCoeffs& f,
                                             const std::vector<std::vector<double>>& weights,
                                             const Exec& exec);

/// The refinement above from `start` for channel `channel` of f: a local minimum (the
/// compass search, first step `step` radians). Thread-safe; `basis` of f's lmax.
SphereMinimum refine_minimum(const ShCoeffs& f, int channel, const Basis& basis, Vec3 start, double step,
                             const CancelToken& cancel);

/// Minimum of every channel of f over the sphere: grid, then refinement.
/// Throws Error(unsupported) if f.lmax() > kMaxMinimumLmax.
std::vector<SphereMinimum> sphere_minimum(const ShCoeffs& f, const Exec& exec);

}  // namespace shbake::sh
