// SPDX-License-Identifier: MIT
#include "sh/irradiance.h"

#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::sh {

std::vector<double> lambert_coefficients(int lmax) {
  if (lmax < 0 || lmax > kMaxLmax) {
    throw Error(ErrorKind::invalid_argument, "lambert_coefficients: lmax " + std::to_string(lmax) +
                                                 " is outside 0.." + std::to_string(kMaxLmax));
  }
  std::vector<double> a(static_cast<std::size_t>(lmax) + 1, 0.0);
  a[0] = kPi;
  if (lmax >= 1) a[1] = 2.0 * kPi / 3.0;
  double g = 1.0;  // g_l = C(l, l/2) / 2^l for the current even l
  for (int l = 2; l <= lmax; l += 2) {
    g *= static_cast<double>(l - 1) / static_cast<double>(l);
    const double sign = (l / 2 - 1) % 2 == 0 ? 1.0 : -1.0;
    a[static_cast<std::size_t>(l)] =
        sign * 2.0 * kPi * g / (static_cast<double>(l + 2) * static_cast<double>(l - 1));
  }
  return a;
}

void scale_bands(ShCoeffs& c, const std::vector<double>& weights) {
  for (int l = 0; l <= c.lmax(); ++l) {
    const double w = weights[static_cast<std::size_t>(l)];
    for (int m = -l; m <= l; ++m) {
      for (int ch = 0; ch < c.channels(); ++ch) c(sh_index(l, m), ch) *= w;
    }
  }
}

ShCoeffs irradiance_from_radiance(const ShCoeffs& radiance) {
  ShCoeffs e = radiance;
  scale_bands(e, lambert_coefficients(radiance.lmax()));
  return e;
}

Mat4 irradiance_matrix(const ShCoeffs& radiance, int channel, double scale) {
  auto at = [&](int l, int m) {
    return l <= radiance.lmax() ? scale * radiance(sh_index(l, m), channel) : 0.0;
  };
  const double l00 = at(0, 0);
  const double l1m1 = at(1, -1), l10 = at(1, 0), l11 = at(1, 1);
  const double l2m2 = at(2, -2), l2m1 = at(2, -1), l20 = at(2, 0), l21 = at(2, 1), l22 = at(2, 2);
  Mat4 m{};
  m[0] = {kRhC1 * l22, kRhC1 * l2m2, kRhC1 * l21, kRhC2 * l11};
  m[1] = {kRhC1 * l2m2, -kRhC1 * l22, kRhC1 * l2m1, kRhC2 * l1m1};
  m[2] = {kRhC1 * l21, kRhC1 * l2m1, kRhC3 * l20, kRhC2 * l10};
  m[3] = {kRhC2 * l11, kRhC2 * l1m1, kRhC2 * l10, kRhC4 * l00 - kRhC5 * l20};
  return m;
}

double quadratic_form(const Mat4& m, double x, double y, double z) noexcept {
  const double n[4] = {x, y, z, 1.0};
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < 4; ++j) row += m[i][j] * n[j];
    sum += n[i] * row;
  }
  return sum;
}

}  // namespace shbake::sh
