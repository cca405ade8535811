// SPDX-License-Identifier: MIT
#include "core/gauss_legendre.h"

#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake {

GaussLegendre gauss_legendre(int n) {
  if (n < 1 || n > 100000) {
    throw Error(ErrorKind::invalid_argument,
                "gauss_legendre: " + std::to_string(n) + " points (expected 1..100000)");
  }
  const auto un = static_cast<std::size_t>(n);
  GaussLegendre rule{std::vector<double>(un), std::vector<double>(un)};
  const int half = (n + 1) / 2;
  for (int k = 1; k <= half; ++k) {
    // k-th largest root; Newton on P_n from the asymptotic estimate.
    double x = std::cos(kPi * (k - 0.25) / (n + 0.5));
    double dp = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 1 ? x : p1;
      const double pn1 = n == 1 ? 1.0 : p0;
      // P_n'(x) = n (x P_n - P_n-1) / (x^2 - 1)
      dp = n * (x * pn - pn1) / (x * x - 1.0);
      const double step = pn / dp;
      x -= step;
      if (std::fabs(step) <= 1e-16 * std::fmax(1.0, std::fabs(x))) {
        // One more evaluation of the derivative at the converged root for the weight.
        double q0 = 1.0, q1 = x;
        for (int j = 2; j <= n; ++j) {
          const double q2 = ((2.0 * j - 1.0) * x * q1 - (j - 1.0) * q0) / j;
          q0 = q1;
          q1 = q2;
        }
        const double qn = n == 1 ? x : q1;
        const double qn1 = n == 1 ? 1.0 : q0;
        dp = n * (x * qn - qn1) / (x * x - 1.0);
        break;
      }
    }
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    const auto hi = static_cast<std::size_t>(n - k);
    const auto lo = static_cast<std::size_t>(k - 1);
    rule.nodes[hi] = x;
    rule.nodes[lo] = -x;
    rule.weights[hi] = w;
    rule.weights[lo] = w;
  }
  if (n % 2 == 1) rule.nodes[static_cast<std::size_t>(n / 2)] = 0.0;
  return rule;
}

}  // namespace shbake
