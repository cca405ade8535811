// SPDX-License-Identifier: MIT
// Exact D(M) for the signed axis permutations M that keep the polar axis: M e_z = +-e_z.
//
// These are the 16 matrices M = [[B, 0], [0, s]] with B a signed 2x2 permutation (a turn
// about z by k * 90 degrees, possibly followed by the mirror y -> -y) and s = +-1. In the
// basis of sh/coeffs.h, with g = D(M) f meaning g(w) = f(M^T w) (sh/rotation.h):
//  * Rz(t) acts on each pair (m, -m), m > 0, as g_m = cos(mt) f_m - sin(mt) f_-m,
//    g_-m = sin(mt) f_m + cos(mt) f_-m; for t = k * 90 degrees cos(mt), sin(mt) are 0 or
//    +-1, so this is a swap of f_m and f_-m with sign changes;
//  * the mirror diag(1, -1, 1) takes phi to -phi: g_-m = -f_-m (m > 0), other terms kept;
//  * the mirror diag(1, 1, -1) takes theta to pi - theta, and
//    P̄_lm(-x) = (-1)^(l+m) P̄_lm(x): g_l,+-m = (-1)^(l+m) f_l,+-m.
// With B = Rz(t) or B = Rz(t) diag(1, -1) (cos t = B00, sin t = B10 in both cases),
// D(M) = D(Rz(t)) [D(diag(1,-1,1))] D(diag(1,1,s)). Every output value is an input value
// or its negative, so the result is exact at any lmax: no rounding, no tables, O(lmax^2).
#pragma once

#include "core/mat3.h"
#include "sh/coeffs.h"

namespace shbake::sh {

/// True when every entry of m is exactly 0 or +-1, m is a signed permutation and
/// |m(2, 2)| == 1 (it maps the polar axis to itself or its opposite).
bool keeps_polar_axis(const Mat3& m) noexcept;

/// D(m) c for every channel, exactly. Throws Error(invalid_argument) unless
/// keeps_polar_axis(m).
ShCoeffs apply_polar_permutation(const ShCoeffs& c, const Mat3& m);

}  // namespace shbake::sh
