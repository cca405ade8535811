// SPDX-License-Identifier: MIT
// Gauss-Legendre quadrature rules on [-1, 1] and on any interval.
//
// An n-point rule integrates polynomials of degree <= 2n - 1 exactly. Nodes are the roots
// of the Legendre polynomial P_n, found by Newton's method on the three-term recurrence
// (n + 1) P_n+1 = (2n + 1) x P_n - n P_n-1, started from Tricomi's asymptotic estimate
// x_k ~ cos(pi (k - 1/4) / (n + 1/2)); weights w_k = 2 / ((1 - x_k^2) P_n'(x_k)^2).
// Nodes come in exact +- pairs (the rule is symmetric by construction) and are sorted
// ascending. Accurate to a few ulp for n <= 1000 (tests/unit/core/gauss_legendre_test.cpp).
#pragma once

#include <vector>

namespace shbake {

struct GaussLegendre {
  std::vector<double> nodes;    ///< ascending, in (-1, 1)
  std::vector<double> weights;  ///< positive, summing to 2
};

/// The n-point rule on [-1, 1]. Throws Error(invalid_argument) unless 1 <= n <= 100000.
GaussLegendre gauss_legendre(int n);

}  // namespace shbake
