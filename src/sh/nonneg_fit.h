// SPDX-License-Identifier: MIT
// The non-negative least-squares irradiance fit: the SH coefficients closest to the given
// irradiance coefficients, in the L2 norm over the sphere, whose reconstruction is >= 0 at a
// dense set of normals; an alternative to deringing windows (sh/window.h) that changes
// only what it must (docs/numerics.md#nonnegative-fit).
//
// Conventions: see sh/coeffs.h. By Parseval, the squared L2 error over the sphere of an
// SH function is the squared distance of its coefficient vectors, so per channel the fit is
// the quadratic programme
//   minimise |x - e|^2  subject to  Y(n_k) . x >= delta  for every sample normal n_k,
// with e the channel's coefficients, Y(n) the basis vector at n and delta a margin of 1e-7
// times the channel's mean irradiance e_00 Y_00 (0 when the mean is not positive), which
// keeps the result >= 0 between the samples once the search below has run.
//
// Solver (project_onto_cone): shifting x by delta times the constant function turns the
// constraints into B x >= 0, a polyhedral cone, and the programme into the projection of e
// onto it. Its Lagrange dual is a non-negative least-squares problem in the multipliers,
//   x = e + B^T lambda,  lambda = argmin_{lambda >= 0} |B^T lambda + e|^2,
// solved by the active-set method of Lawson and Hanson [1, ch. 23], with each subproblem on
// the passive set solved by QR (modified Gram-Schmidt, reorthogonalised). The KKT
// conditions (x = e + B^T lambda, lambda >= 0, B x >= 0, lambda_k (B x)_k = 0) hold at the
// end to rounding; tests/unit/sh/nonneg_fit_test.cpp checks each one.
//
// Samples: the grid of sh/sphere_samples.h (64 rows, 8192 normals by default). The sampled
// constraints leave dips between samples of up to about h^2 |E''| / 8 (h ~ 0.05 rad): a
// fit pressed against the floor has a narrow dip between every two active samples, which
// the coarser grid of sh/sphere_min.h can miss (measured: -2.4e-3 against a mean of 17 at
// lmax 4 on a 1e5 sun). So after each solve the fit is also evaluated on a check grid four
// times finer (256 rows, 131 072 normals), every local minimum of it below 2 delta is
// refined by the compass search of sh/sphere_min.h, and every refined minimum below 0, with
// the sphere search's own, joins the constraints; the programme is solved again, at most 8
// rounds. If a dip remains, the constant term is raised by twice the deepest one found, so
// the reported minimum is >= 0.
//
// Bands (FitBands): `all` lets the fit change every coefficient. `irradiance` holds at 0
// the bands no irradiance has content in (odd l >= 3, where the clamped-cosine factor A_l
// of sh/irradiance.h is 0) and fits only l = 0, 1 and even l: the result is then still
// the irradiance A_l L'_lm of some radiance L' (L'_lm = x_lm / A_l), which engine formats
// that store radiance or A_l L can carry. For lmax <= 2 both are the same programme. The
// held bands of e must be 0; the constraint rows and unknowns are those of the free
// coefficients only.
//
// Scaling: every step is a sum, product, quotient, comparison or square root of a sum of
// squares, so scaling e by a power of two scales the fit by it exactly (barring underflow).
//
// Determinism: channels are independent and each is solved by a fixed sequence of
// operations; results do not depend on the thread count.
//
// References:
//   [1] C. L. Lawson, R. J. Hanson, "Solving Least Squares Problems", Prentice-Hall 1974
//       (SIAM reprint 1995), chapter 23, algorithm NNLS.
#pragma once

#include <span>
#include <vector>

#include "core/parallel.h"
#include "sh/coeffs.h"

namespace shbake::sh {

/// Highest lmax the fit accepts ((lmax + 1)^2 unknowns per channel).
inline constexpr int kMaxNonNegativeFitLmax = 8;

struct ConeProjection {
  std::vector<double> x;            ///< the nearest point of {x : B x >= 0} to e
  std::vector<double> multipliers;  ///< lambda_k >= 0, one per row of B
  int iterations = 0;               ///< Lawson-Hanson inner iterations
};

/// argmin |x - e|^2 over {x : rows x >= 0}, rows row-major (rows.size() = K n, n = e.size()).
/// Throws Error(invalid_argument) for mismatched sizes, Error(internal) if the iteration
/// limit (3 K + 100) is reached.
ConeProjection project_onto_cone(std::span<const double> e, std::span<const double> rows);

/// Which coefficients the fit may change (see the file comment).
enum class FitBands { all, irradiance };

struct NonNegativeFitOptions {
  FitBands bands = FitBands::all;
  int sample_rows = 64;    ///< rows of the constraint grid (sh/sphere_samples.h)
  int check_rows = 256;    ///< rows of the grid searched for dips between the samples
  double margin = 1e-7;    ///< delta, relative to the channel's mean irradiance
  int max_rounds = 8;      ///< solves with added minimum directions
};

struct NonNegativeFit {
  bool needed = false;              ///< false when e was already >= 0 (then coeffs = e)
  ShCoeffs coeffs{0, 1};            ///< the fitted coefficients (irradiance E_lm)
  std::vector<double> rms_change;   ///< per channel: sqrt(|x - e|^2 / (4 pi))
  std::vector<double> min_before;   ///< per channel: minimum over the sphere of e
  std::vector<double> min_after;    ///< per channel: of the fit (>= 0)
  std::vector<int> active;          ///< per channel: constraints with lambda_k > 0
  std::vector<int> rounds;          ///< per channel: solves run
};

/// The fit of every channel of the irradiance coefficients e. Throws
/// Error(unsupported) for e.lmax() > kMaxNonNegativeFitLmax, Error(invalid_argument) for
/// bad options or, with FitBands::irradiance, a non-zero coefficient in a held band.
NonNegativeFit nonnegative_fit(const ShCoeffs& e, const NonNegativeFitOptions& options, const Exec& exec);

}  // namespace shbake::sh
