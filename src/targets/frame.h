// SPDX-License-Identifier: MIT
// Re-expressing SH coefficients in another frame (pure math on coefficients).
//
// Conventions: see sh/coeffs.h. If directions d of the current frame become d' = R d in the
// target frame (R orthogonal, a rotation or a mirror), a function f(d) is the function
// g(d') = f(R^T d') there, and
//   g_lm = integral of f(R^T d') Y_lm(d') dd'.
// The integrand is a polynomial of degree <= 2 lmax in (x, y, z), so the product rule of
// (lmax + 1) Gauss-Legendre nodes in z and (2 lmax + 2) equally spaced azimuths integrates it
// exactly; g is therefore exact to rounding for any R. Cost O(lmax^4); meant for the small
// degrees of engine targets (lmax <= 8 or so), not for bulk rotation.
#pragma once

#include "core/axes.h"
#include "core/mat3.h"
#include "sh/coeffs.h"

namespace shbake::targets {

/// The matrix of a signed permutation: apply(d) == axes_matrix(a) * d.
Mat3 axes_matrix(const Axes& a);

/// Coefficients of the same function in the frame d' = r d. Precondition: r orthogonal.
sh::ShCoeffs change_frame(const sh::ShCoeffs& c, const Mat3& r);

}  // namespace shbake::targets
