// SPDX-License-Identifier: MIT
// Reconstruction of SH-represented functions at directions: f_c(d) = sum_i c(i, c) Y_i(d).
//
// Conventions: see sh/coeffs.h.
//
// Summation order (both forms): per channel, c(i, c) Y_i added one at a time in ascending
// index i, starting from 0, in double, each Y_i formed by sh/basis.h. The many-direction
// form gives the same bits as the one-direction form for every direction, on every
// instruction set and whatever else is evaluated with it.
#pragma once

#include <span>
#include <vector>

#include "core/isa.h"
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

struct EvaluateOptions {
  IsaChoice isa = IsaChoice::best;  ///< the build of the kernel (all give the same bytes)
};

/// Evaluates every channel of `c` at every direction: out[k * c.channels() + ch] is
/// channel ch at dirs[k]. Never forms the whole basis: for lmax > kMaxFixedLmax the
/// recurrence runs row by row for 8 directions at once (sh/evaluate_rows.inc), holding
/// O(lmax) values per direction, and each row is added as it comes out; below, the fixed
/// polynomials per direction. Allocates O(lmax + channels) doubles per call.
/// Preconditions: basis.lmax() >= c.lmax(); every dir a unit vector;
/// out.size() >= dirs.size() * c.channels().
void evaluate(const ShCoeffs& c, const Basis& basis, std::span<const Vec3> dirs, std::span<double> out,
              const EvaluateOptions& options = {});

/// Convenience form: allocates its own scratch; returns one value per channel.
std::vector<double> evaluate(const ShCoeffs& c, Vec3 dir);

}  // namespace shbake::sh
