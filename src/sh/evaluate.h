// SPDX-License-Identifier: MIT
// Reconstruction of SH-represented functions at directions: f_c(d) = sum_i c(i, c) Y_i(d).
//
// Conventions: see sh/coeffs.h.
#pragma once

#include <span>
#include <vector>

#include "core/vec3.h"
#include "sh/basis.h"
#include "sh/coeffs.h"

namespace shbake::sh {

/// Evaluates every channel of `c` at direction `dir` into out[0 .. c.channels()).
/// `scratch` receives the basis values and must hold basis.size() doubles.
/// Preconditions: basis.lmax() >= c.lmax(); dir is a unit vector;
/// out.size() >= c.channels(). Sums in ascending index order in double.
void evaluate(const ShCoeffs& c, const Basis& basis, Vec3 dir, std::span<double> scratch,
              std::span<double> out) noexcept;

/// Convenience form: allocates its own scratch; returns one value per channel.
std::vector<double> evaluate(const ShCoeffs& c, Vec3 dir);

}  // namespace shbake::sh
