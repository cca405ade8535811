// SPDX-License-Identifier: MIT
#include "brdf/models.h"

#include <cmath>

#include "core/constants.h"

namespace shbake::brdf {
namespace {

bool below(Vec3 wi, Vec3 wo) noexcept { return !(wi.z > 0.0) || wo.z < 0.0; }

}  // namespace

double lambert(Vec3 wi, Vec3 wo, const LambertParams& p) noexcept {
  if (below(wi, wo)) return 0.0;
  return p.albedo / kPi;
}

double phong(Vec3 wi, Vec3 wo, const PhongParams& p) noexcept {
  if (below(wi, wo)) return 0.0;
  const double c = dot(wi, mirror(wo));
  if (!(c > 0.0)) return 0.0;
  return p.albedo * (p.exponent + 2.0) / kTwoPi * std::pow(c, p.exponent);
}

double blinn_phong_normalization(double n) noexcept {
  return (n + 2.0) * (n + 4.0) / (8.0 * kPi * (n + std::exp2(-0.5 * n)));
}

double blinn_phong(Vec3 wi, Vec3 wo, const BlinnPhongParams& p) noexcept {
  if (below(wi, wo)) return 0.0;
  const Vec3 h = wi + wo;
  const double len = length(h);
  if (!(len > 0.0)) return 0.0;
  const double c = h.z / len;
  return p.albedo * blinn_phong_normalization(p.exponent) * std::pow(c, p.exponent);
}

double ggx_d(double cos_h, double alpha) noexcept {
  const double a2 = alpha * alpha;
  const double q = cos_h * cos_h * (a2 - 1.0) + 1.0;
  return a2 / (kPi * q * q);
}

double ggx_visibility(double cos_i, double cos_o, double alpha) noexcept {
  const double a2 = alpha * alpha;
  const double li = cos_o * std::sqrt(cos_i * cos_i * (1.0 - a2) + a2);
  const double lo = cos_i * std::sqrt(cos_o * cos_o * (1.0 - a2) + a2);
  return 0.5 / (li + lo);
}

double ggx(Vec3 wi, Vec3 wo, const GgxParams& p) noexcept {
  if (below(wi, wo)) return 0.0;
  const Vec3 sum = wi + wo;
  const double len = length(sum);
  if (!(len > 0.0)) return 0.0;
  const Vec3 h = (1.0 / len) * sum;
  const double voh = std::fmax(0.0, dot(wo, h));
  const double q = 1.0 - voh, q2 = q * q;
  const double f = p.f0 + (1.0 - p.f0) * (q2 * q2 * q);
  return ggx_d(h.z, p.alpha) * ggx_visibility(wi.z, wo.z, p.alpha) * f;
}

double oren_nayar(Vec3 wi, Vec3 wo, const OrenNayarParams& p) noexcept {
  if (below(wi, wo)) return 0.0;
  const double s2 = p.sigma * p.sigma;
  const double a = 1.0 - 0.5 * s2 / (s2 + 0.33);
  const double b = 0.45 * s2 / (s2 + 0.09);
  const double tangential = std::fmax(0.0, wi.x * wo.x + wi.y * wo.y);
  return p.albedo / kPi * (a + b * tangential / std::fmax(wi.z, wo.z));
}

}  // namespace shbake::brdf
