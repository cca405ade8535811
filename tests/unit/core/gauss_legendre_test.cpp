// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "core/gauss_legendre.h"

namespace t_unit_core_gauss_legendre_test {

using shbake::gauss_legendre;

TEST_CASE("Gauss-Legendre rules integrate polynomials of degree 2n - 1 exactly", "[core][quadrature]") {
  // The integral of x^k over [-1, 1] is 2 / (k + 1) for even k and 0 for odd k. Rounding of
  // nodes and weights: a few ulp per term, summed over n terms of size <= 1.
  constexpr double kTol = 1e-14;
  for (int n : {1, 2, 3, 7, 16, 33, 64, 200}) {
    const auto rule = gauss_legendre(n);
    REQUIRE(rule.nodes.size() == static_cast<std::size_t>(n));
    for (int k = 0; k <= 2 * n - 1 && k <= 60; ++k) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], k);
      const double exact = k % 2 == 1 ? 0.0 : 2.0 / (k + 1);
      INFO("n " << n << " k " << k);
      CHECK(std::fabs(sum - exact) <= kTol);
    }
    for (int i = 0; i + 1 < n; ++i) CHECK(rule.nodes[i] < rule.nodes[i + 1]);
    for (int i = 0; i < n; ++i) {
      CHECK(rule.nodes[i] == -rule.nodes[n - 1 - i]);
      CHECK(rule.weights[i] > 0.0);
    }
  }
}

TEST_CASE("Gauss-Legendre nodes are the roots of P_n", "[core][quadrature]") {
  // Bonnet's recurrence evaluated independently at the nodes; |P_n| <= 1 on [-1, 1], and the
  // derivative is O(n^2), so a node accurate to ~1 ulp leaves |P_n| ~ n^2 1e-16.
  for (int n : {5, 50, 500}) {
    const auto rule = gauss_legendre(n);
    for (const double x : rule.nodes) {
      long double p0 = 1, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const long double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      CHECK(std::fabs(static_cast<double>(p1)) <= 4e-16 * n * n);
    }
  }
  CHECK_THROWS_AS(gauss_legendre(0), shbake::Error);
}

}  // namespace t_unit_core_gauss_legendre_test
