// SPDX-License-Identifier: MIT
// Projection of a reduced map (envmap/downsample.h) onto SH, every part of every cell (the
// positive or the negative values of one channel) a point contribution to its channel:
//   L_lm = sum over parts of F g_l Y_lm(Q A d),   g_l = |m|^(l (l + 1) / 2),
// with F a part's flux, d its flux-weighted centroid and |m| the length of its mean
// direction (envmap::ReducedPart), A the --axes frame change and Q the rotation of
// envmap::ProjectOptions.
//
// Why g_l: the integral of Y_lm over a cell's flux is F Y_lm(d) times the mean of
// P_l(cos angle to d) over the flux (Funk-Hecke, for a spread symmetric about d). For the
// spherical heat kernel of duration t that mean is exactly exp(-l (l + 1) t) and |m| is
// exp(-2 t), hence g_l = |m|^(l (l + 1) / 2): exact for l <= 1 (band 1 is the first
// moment, F |m| d, whatever the spread), and for any small isotropic spread s^2 it is
// 1 - l (l + 1) s^2 / 4 + O(s^4), the second-order term of the integral. Without it a
// point overestimates band l by that much. What remains is the anisotropic part of the
// spread (cells near the grid's poles, elongated features) and higher moments of the
// content within a cell.
//
// Everything is in double, so L_00 = Y_00 sum F_c carries the source's total flux to
// rounding (about 1e-15 relative, far inside 1e-12).
//
// Determinism: grid rows are dealt to a fixed number of lanes (row r to lane r mod P, P a
// function of lmax only); each lane sums its rows in ascending order into a per-row partial
// added in ascending order, and the lanes are added in ascending order: identical bytes for
// any thread count.
#pragma once

#include "envmap/downsample.h"
#include "envmap/project.h"
#include "sh/coeffs.h"

namespace shbake::envmap {

/// Throws Error(invalid_argument) for options.lmax outside [0, sh::kMaxLmax].
sh::ShCoeffs project_reduced(const ReducedMap& map, const ProjectOptions& options);

}  // namespace shbake::envmap
