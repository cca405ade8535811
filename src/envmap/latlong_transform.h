// SPDX-License-Identifier: MIT
// Separable SH transform of lat-long maps, cost O(H W lmax + H lmax^2) instead of the
// per-texel O(H W lmax^2) of envmap::Projector.
//
// A lat-long grid is regular in angles about its own polar axis, +Y (the image's top). In
// the grid-aligned frame g = (d_z, d_x, d_y) (the --axes permutation "z,x,y"), row y has
// polar angle theta_y = pi (y + 0.5) / H and texel x has azimuth
// phi_x = atan2(g_y, g_x) = longitude = pi - 2 pi (x + 0.5) / W, so every basis function
// factors into a row part and a column part:
//   Y_l,+-m(g) = sqrt(2) P̄_lm(cos theta_y) {cos, sin}(m phi_x).
// Per row, the Fourier sums F_m = sum_x L_x e^{i m phi_x} for m <= lmax are a DFT of the
// row at the first lmax + 1 frequencies; they are formed exactly from a table of the W-th
// roots of unity, e^{i m phi_x} = e^{i m phi_0} w^{-(m x mod W)}, so no trigonometric
// recurrence error grows with m or x. Then
//   C_l0 += dOmega_y P̄_l0 Re F_0,  C_l,m += dOmega_y sqrt(2) P̄_lm Re F_m,
//   C_l,-m += dOmega_y sqrt(2) P̄_lm Im F_m,
// with dOmega_y the exact row solid angle (envmap/latlong.h). The result equals the
// per-texel projection with axes "z,x,y" up to rounding (tests/unit/envmap/
// latlong_transform_test.cpp); coefficients in any other frame follow by an SH rotation.
// See the separable transforms of SHTOOLS [1].
//
// Determinism and streaming follow envmap::Projector: rows go to lmax-dependent lanes,
// each summed in ascending row order, lanes added in ascending order.
//
// [1] M. A. Wieczorek, M. Meschede, "SHTools: Tools for Working with Spherical
//     Harmonics", Geochem. Geophys. Geosyst. 19 (2018), sec. 3 (SHExpandDH).
#pragma once

#include <memory>
#include <span>

#include "core/parallel.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

class LatLongTransform {
 public:
  /// Throws Error(invalid_argument) for a non-positive size or lmax outside
  /// [0, sh::kMaxLmax].
  LatLongTransform(int width, int height, int lmax, const Exec& exec = {});
  ~LatLongTransform();
  LatLongTransform(const LatLongTransform&) = delete;
  LatLongTransform& operator=(const LatLongTransform&) = delete;

  /// Adds rows [y0, y0 + rows) of float R, G, B (3 per texel, row-major), in ascending
  /// contiguous order from row 0; values must be finite.
  void add_rows(int y0, int rows, std::span<const float> rgb);
  bool complete() const noexcept;

  /// Coefficients in the grid-aligned frame g = (d_z, d_x, d_y). Throws Error(internal)
  /// unless complete().
  sh::ShCoeffs result() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace shbake::envmap
