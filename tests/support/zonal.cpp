// SPDX-License-Identifier: MIT
#include "support/zonal.h"

#include <cmath>
#include <vector>

namespace shbake::test {
namespace {

long double legendre(int l, long double x) {
  long double p0 = 1, p1 = x;
  if (l == 0) return p0;
  for (int j = 2; j <= l; ++j) {
    const long double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

}  // namespace

long double legendre_moment(int k, int l) {
  // n-point Gauss-Legendre on [0, 1], n > (k + l + 1) / 2; nodes by Newton in long double.
  const int n = (k + l) / 2 + 2;
  const long double pi = 3.141592653589793238462643383279502884L;
  long double sum = 0;
  for (int i = 1; i <= n; ++i) {
    long double x = std::cos(pi * (i - 0.25L) / (n + 0.5L)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      const long double pn = legendre(n, x), pn1 = legendre(n - 1, x);
      dp = n * (x * pn - pn1) / (x * x - 1);
      const long double step = pn / dp;
      x -= step;
      if (std::fabs(step) < 1e-19L) break;
    }
    dp = n * (x * legendre(n, x) - legendre(n - 1, x)) / (x * x - 1);
    const long double w = 2 / ((1 - x * x) * dp * dp);
    const long double u = 0.5L * (x + 1);
    sum += 0.5L * w * std::pow(u, k) * legendre(l, u);
  }
  return sum;
}

double clamped_cosine_a(int l) {
  const double pi = 3.14159265358979323846;
  if (l == 0) return pi;
  if (l == 1) return 2.0 * pi / 3.0;
  if (l % 2 == 1) return 0.0;
  // 2 pi (-1)^(l/2 - 1) / ((l + 2)(l - 1)) * C(l, l/2) / 2^l, the binomial as a product.
  double c = 1.0;
  for (int k = 1; k <= l / 2; ++k) c *= (l / 2.0 + k) / (4.0 * k);
  const double sign = (l / 2 - 1) % 2 == 0 ? 1.0 : -1.0;
  return 2.0 * pi * sign / ((l + 2.0) * (l - 1.0)) * c;
}

}  // namespace shbake::test
