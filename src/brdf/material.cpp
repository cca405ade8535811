// SPDX-License-Identifier: MIT
#include "brdf/material.h"

#include <cmath>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::brdf {
namespace {

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

constexpr double kHalfPi = 0.5 * kPi;

}  // namespace

Material::Material(Params params) : params_(std::move(params)) {
  std::visit(Overload{
                 [](const LambertParams& p) { check_range(ModelKind::lambert, Parameter::albedo, p.albedo); },
                 [](const PhongParams& p) {
                   check_range(ModelKind::phong, Parameter::albedo, p.albedo);
                   check_range(ModelKind::phong, Parameter::exponent, p.exponent);
                 },
                 [](const BlinnPhongParams& p) {
                   check_range(ModelKind::blinn_phong, Parameter::albedo, p.albedo);
                   check_range(ModelKind::blinn_phong, Parameter::exponent, p.exponent);
                 },
                 [](const GgxParams& p) {
                   check_range(ModelKind::ggx, Parameter::alpha, p.alpha);
                   check_range(ModelKind::ggx, Parameter::f0, p.f0);
                 },
                 [](const OrenNayarParams& p) {
                   check_range(ModelKind::oren_nayar, Parameter::albedo, p.albedo);
                   check_range(ModelKind::oren_nayar, Parameter::sigma, p.sigma);
                 },
                 [](const MeasuredParams& p) {
                   if (!p.table || p.table->rgb.size() != 3 * p.table->channel_size() ||
                       p.table->channel_size() == 0) {
                     throw Error(ErrorKind::invalid_argument, "measured: no complete table given");
                   }
                 },
             },
             params_);
}

ModelKind Material::kind() const noexcept {
  return static_cast<ModelKind>(params_.index());
}

int Material::channels() const noexcept { return kind() == ModelKind::measured ? 3 : 1; }

void Material::eval(Vec3 wi, Vec3 wo, std::span<double> out) const noexcept {
  switch (kind()) {
    case ModelKind::lambert: out[0] = lambert(wi, wo, std::get<LambertParams>(params_)); return;
    case ModelKind::phong: out[0] = phong(wi, wo, std::get<PhongParams>(params_)); return;
    case ModelKind::blinn_phong:
      out[0] = blinn_phong(wi, wo, std::get<BlinnPhongParams>(params_));
      return;
    case ModelKind::ggx: out[0] = ggx(wi, wo, std::get<GgxParams>(params_)); return;
    case ModelKind::oren_nayar:
      out[0] = oren_nayar(wi, wo, std::get<OrenNayarParams>(params_));
      return;
    case ModelKind::measured: {
      const auto& p = std::get<MeasuredParams>(params_);
      const auto rgb = merl_eval(*p.table, wi, wo, p.lookup);
      out[0] = rgb[0];
      out[1] = rgb[1];
      out[2] = rgb[2];
      return;
    }
  }
}

LobeHint Material::lobe(Vec3 wo) const noexcept {
  LobeHint h;
  const Vec3 r = mirror(wo);
  switch (kind()) {
    case ModelKind::lambert: return h;
    case ModelKind::oren_nayar:
      // Kink where z_i = z_o (the max in the denominator), a cone about the normal.
      h.kink = std::acos(std::fmin(1.0, std::fmax(0.0, wo.z)));
      return h;
    case ModelKind::phong: {
      // cos^n(t) ~ exp(-n t^2 / 2): width 1/sqrt(n); zero beyond 90 degrees from r.
      const double n = std::get<PhongParams>(params_).exponent;
      h.axis = r;
      h.width = n > 0.0 ? std::fmin(kHalfPi, 1.0 / std::sqrt(n)) : kHalfPi;
      h.support = kHalfPi;
      return h;
    }
    case ModelKind::blinn_phong: {
      // (h . z)^n ~ exp(-n theta_h^2 / 2): width 1/sqrt(n) in the half vector's polar angle
      // (about twice that in w_i about r).
      const double n = std::get<BlinnPhongParams>(params_).exponent;
      h.half_vector = true;
      h.width = n > 0.0 ? std::fmin(kHalfPi, 1.0 / std::sqrt(n)) : kHalfPi;
      return h;
    }
    case ModelKind::ggx:
      // D has half width ~alpha in the half vector (whose chart is polar about the normal);
      // its long tails are covered by the geometrically growing panels of the quadrature.
      h.half_vector = true;
      h.width = std::get<GgxParams>(params_).alpha;
      return h;
    case ModelKind::measured:
      // Unknown lobe: a narrow first panel about r, geometric panels cover the rest.
      h.half_vector = true;
      h.width = 0.05;
      return h;
  }
  return h;
}

std::string Material::description() const {
  switch (kind()) {
    case ModelKind::lambert: return "f = albedo / pi";
    case ModelKind::phong:
      return "energy-normalised Phong (Lafortune-Willems 1994): f = albedo (n + 2) / (2 pi) "
             "max(0, w_i . mirror(w_o))^n, n = exponent";
    case ModelKind::blinn_phong:
      return "Blinn-Phong: f = albedo (n + 2)(n + 4) / (8 pi (n + 2^(-n/2))) (h . z)^n, "
             "h = normalize(w_i + w_o), n = exponent; albedo exact at normal incidence";
    case ModelKind::ggx:
      return "Cook-Torrance microfacet BRDF: f = D G2 F / (4 cos_i cos_o), GGX D with alpha = "
             "perceptual_roughness^2, height-correlated Smith G2, Schlick F = f0 + (1 - f0) "
             "(1 - w_o . h)^5; single scattering";
    case ModelKind::oren_nayar:
      return "Oren-Nayar qualitative model (1994, eq. 30): f = albedo / pi (A + B max(0, "
             "cos(phi_i - phi_o)) sin(max(theta_i, theta_o)) tan(min(theta_i, theta_o))), "
             "A = 1 - 0.5 s^2 / (s^2 + 0.33), B = 0.45 s^2 / (s^2 + 0.09), s = sigma in radians";
    case ModelKind::measured:
      return "measured isotropic BRDF in the MERL binary layout (Matusik et al. 2003), "
             "R, G, B scaled by 1/1500, 1.15/1500, 1.66/1500, half/difference angle "
             "parameterisation (Rusinkiewicz 1998)";
  }
  return {};
}

std::vector<MaterialParameter> Material::parameters() const {
  return std::visit(
      Overload{
          [](const LambertParams& p) {
            return std::vector<MaterialParameter>{{"albedo", p.albedo}};
          },
          [](const PhongParams& p) {
            return std::vector<MaterialParameter>{{"exponent", p.exponent}, {"albedo", p.albedo}};
          },
          [](const BlinnPhongParams& p) {
            return std::vector<MaterialParameter>{{"exponent", p.exponent}, {"albedo", p.albedo}};
          },
          [](const GgxParams& p) {
            return std::vector<MaterialParameter>{
                {"alpha", p.alpha}, {"perceptual_roughness", std::sqrt(p.alpha)}, {"f0", p.f0}};
          },
          [](const OrenNayarParams& p) {
            return std::vector<MaterialParameter>{{"sigma_rad", p.sigma}, {"albedo", p.albedo}};
          },
          [](const MeasuredParams& p) {
            const MerlTable& t = *p.table;
            return std::vector<MaterialParameter>{
                {"source", p.source},
                {"sha256", p.sha256},
                {"table", std::to_string(t.n_h) + "x" + std::to_string(t.n_d) + "x" +
                              std::to_string(t.n_p)},
                {"lookup", word_of(merl_lookups(), p.lookup)}};
          },
      },
      params_);
}

}  // namespace shbake::brdf
