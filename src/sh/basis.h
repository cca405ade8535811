// SPDX-License-Identifier: MIT
// Evaluation of all real spherical harmonics Y_lm, l <= lmax, at a direction.
//
// Conventions: see sh/coeffs.h (orthonormal, no Condon-Shortley phase, i = l(l+1)+m).
//
// Method: the fully normalised associated Legendre functions P̄_lm(cos theta), with
// Y_l0 = P̄_l0 and Y_l,+-m = sqrt(2) P̄_lm {cos m phi, sin m phi}, by the three-term
// recurrence with sectoral seeds [1, eqs. 11-13]:
//   P̄_00 = 1 / sqrt(4 pi),  P̄_mm = sqrt((2m+1)/(2m)) s P̄_m-1,m-1,
//   P̄_m+1,m = sqrt(2m+3) z P̄_mm,
//   P̄_lm = a_lm (z P̄_l-1,m - b_lm P̄_l-2,m),
//   a_lm = sqrt((4l^2-1)/(l^2-m^2)),  b_lm = sqrt(((l-1)^2-m^2)/(4(l-1)^2-1)),
// with z = cos theta and s = sin theta = hypot(x, y) taken from the direction (never
// sqrt(1 - z^2), which loses accuracy near the poles). No factorials are formed.
// cos m phi and sin m phi come from the angle-addition recurrence on (x, y) / s.
//
// Range: the sectoral seed s^m underflows double for large m away from the equator while
// the P̄_lm it seeds are still O(1) at high l [1, sec. 2]. The recurrence therefore carries
// a binary exponent: once a seed falls below 2^-600 it is scaled up by 2^600, the
// l-recurrence runs on scaled values, and results are scaled back (ldexp) when written.
// This extends the usable range to kMaxLmax with row-relative error ~5e-12 at l = 2800
// (docs/numerics.md#basis-recurrence; tests/unit/sh/basis_test.cpp).
//
// The steps (seeds, columns, exponent, azimuth factors) are in sh/basis_steps.inc, which the
// many-direction evaluate (sh/evaluate.h) runs row by row on 8 directions at once.
//
// For lmax <= 4 eval() uses hard-coded polynomials in (x, y, z) (eval_fixed), which are
// independent code tested against the recurrence.
//
// References:
//   [1] S. A. Holmes, W. E. Featherstone, "A unified approach to the Clenshaw summation
//       and the recursive computation of very high degree and order normalised associated
//       Legendre functions", J. Geodesy 76 (2002) 279-299.
//   [2] R. Ramamoorthi, P. Hanrahan, "An Efficient Representation for Irradiance
//       Environment Maps", SIGGRAPH 2001 (the basis constants of l <= 2).
#pragma once

#include <span>
#include <vector>

#include "core/vec3.h"
#include "sh/coeffs.h"

namespace shbake::sh {

/// Highest lmax served by the hard-coded polynomial path.
inline constexpr int kMaxFixedLmax = 4;

/// Precomputed recurrence factors for one lmax. Build once, evaluate many times; eval is
/// const and thread-safe.
class Basis {
 public:
  /// Throws Error(invalid_argument) if lmax is outside [0, kMaxLmax].
  explicit Basis(int lmax);

  int lmax() const noexcept { return lmax_; }
  int size() const noexcept { return num_coeffs(lmax_); }

  /// Writes Y_i(dir) for every i < size() into out[0 .. size()).
  /// Preconditions: dir is a unit vector (|dir| = 1 to rounding); out.size() >= size().
  void eval(Vec3 dir, std::span<double> out) const noexcept;

  /// The general recurrence for any lmax, never the fixed path (the reference for tests).
  void eval_recurrence(Vec3 dir, std::span<double> out) const noexcept;

  /// The recurrence factors, for sh's evaluators (sh/basis_steps.inc): a_lm and b_lm at
  /// l (l + 1) / 2 + m for l >= m + 2, seed sqrt((2m+1)/(2m)) and first sqrt(2m+3) at m.
  struct Factors {
    const double* a;
    const double* b;
    const double* seed;
    const double* first;
  };
  Factors factors() const noexcept;

 private:
  int lmax_;
  std::vector<double> a_;         // a_lm at tri(l, m) for l >= m + 2
  std::vector<double> b_;         // b_lm at tri(l, m) for l >= m + 2
  std::vector<double> seed_;      // sqrt((2m+1)/(2m)) at m >= 1
  std::vector<double> first_;     // sqrt(2m+3) at m
};

/// How the recurrence forms z p for a direction (the comment in basis.cpp): z p (plain,
/// |z| <= 1/2), sign(z) (p - u p) with u = 1 - |z| taken from sin theta (polar), or each
/// column as q + d, the pole's recurrence and a part linear in u (split, u < 2^-40).
enum class DirKind { plain, polar, split };
DirKind dir_kind(Vec3 dir) noexcept;

/// Hard-coded polynomials for lmax <= kMaxFixedLmax. Preconditions as Basis::eval, and
/// 0 <= lmax <= kMaxFixedLmax.
void eval_fixed(int lmax, Vec3 dir, std::span<double> out) noexcept;

}  // namespace shbake::sh
