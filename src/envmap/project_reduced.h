// SPDX-License-Identifier: MIT
// Projection of a reduced map (envmap/downsample.h) onto SH: every cell is a point
// contribution, L_lm = sum over cells c of F_c Y_lm(Q A d_c), with F_c the cell's flux per
// channel, d_c its flux-weighted centroid, A the --axes frame change and Q the rotation of
// envmap::ProjectOptions. Everything is in double, so L_00 = Y_00 sum F_c carries the
// source's total flux to rounding (about 1e-15 relative, far inside 1e-12).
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
