// SPDX-License-Identifier: MIT
// The analytic BRDF models (src/brdf/models.h): reciprocity, non-negativity, white-furnace
// energy bounds and closed-form albedos, integrated with the normal-frame product rule of
// tests/support/hemisphere.h (independent of the library's lobe quadrature).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "brdf/models.h"
#include "core/constants.h"
#include "support/hemisphere.h"

namespace t_unit_brdf_models_test {

using shbake::kPi;
using shbake::Vec3;
using shbake::test::HemisphereRule;
using shbake::test::hemisphere_integral;
using namespace shbake::brdf;

namespace {

using Brdf = std::function<double(Vec3, Vec3)>;

// 256 x 256 nodes of the normal-frame product rule, and a 4x finer one for sharp lobes.
const HemisphereRule kRule{32, 8, 256};
const HemisphereRule kFineRule{128, 8, 1024};

struct Case {
  std::string name;
  Brdf f;
  HemisphereRule rule = kRule;
  // Accuracy of `rule` for the views below short of the horizon, measured against rules 4x
  // finer in each angle (largest difference, rounded up): 2e-16..3.5e-7 for the smooth
  // lobes, 7.6e-7 for GGX 0.3, 1.2e-6 for Oren-Nayar (kinks at z_i = z_o and at 90 degrees
  // of azimuth) and 4e-8 for GGX 0.1 with the fine rule (the coarse one is 1e-2 low at
  // theta_o = 1.45, where the half-vector singularity w_i = -w_o nears the horizon).
  double tol = 1e-6;
};

std::vector<Case> white_models() {
  return {
      {"lambert", [](Vec3 i, Vec3 o) { return lambert(i, o, {1.0}); }},
      {"phong 1", [](Vec3 i, Vec3 o) { return phong(i, o, {1.0, 1.0}); }},
      {"phong 20", [](Vec3 i, Vec3 o) { return phong(i, o, {20.0, 1.0}); }},
      {"blinn-phong 0", [](Vec3 i, Vec3 o) { return blinn_phong(i, o, {0.0, 1.0}); }},
      {"blinn-phong 10", [](Vec3 i, Vec3 o) { return blinn_phong(i, o, {10.0, 1.0}); }},
      {"blinn-phong 100", [](Vec3 i, Vec3 o) { return blinn_phong(i, o, {100.0, 1.0}); }},
      {"ggx 0.3", [](Vec3 i, Vec3 o) { return ggx(i, o, {0.3, 1.0}); }, kRule, 2e-6},
      {"ggx 0.1", [](Vec3 i, Vec3 o) { return ggx(i, o, {0.1, 1.0}); }, kFineRule, 1e-6},
      {"ggx 1", [](Vec3 i, Vec3 o) { return ggx(i, o, {1.0, 1.0}); }},
      {"oren-nayar 0.2", [](Vec3 i, Vec3 o) { return oren_nayar(i, o, {0.2, 1.0}); }, kRule, 2e-6},
      {"oren-nayar 1", [](Vec3 i, Vec3 o) { return oren_nayar(i, o, {1.0, 1.0}); }, kRule, 2e-6},
  };
}

Vec3 view(double theta) {
  return theta >= 0.5 * kPi ? Vec3{1.0, 0.0, 0.0} : Vec3{std::sin(theta), 0.0, std::cos(theta)};
}

double albedo(const Brdf& f, Vec3 wo, const HemisphereRule& rule) {
  return hemisphere_integral([&](Vec3 wi) { return f(wi, wo) * wi.z; }, rule);
}

// At an exactly grazing view the microfacet integrands jump where w_i = -w_o meets the
// horizon and the rules converge as h^2 from below (GGX alpha 0.3: 2e-3 low); such views
// only enter upper bounds and the extrapolated test below.
constexpr double kRuleTol = 1e-6;

// The Oren-Nayar qualitative model is not exactly energy conserving: its albedo reaches
// 1.0152 at grazing views for sigma ~ 0.2 (measured on a sigma grid 0..1.5 with the
// library quadrature); the bound allows that.
constexpr double kOrenNayarGain = 0.02;

}  // namespace

TEST_CASE("BRDF models are reciprocal and non-negative", "[brdf][models]") {
  // Reciprocity holds in exact arithmetic; the two orders differ only by the rounding of a
  // few dot products (GGX's Fresnel uses w_o . h), far below 1e-12 relative.
  constexpr double kRel = 1e-12;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_dir = [&] {
    const double z = u(rng), phi = 2 * kPi * u(rng);
    const double s = std::sqrt(1 - z * z);
    return Vec3{s * std::cos(phi), s * std::sin(phi), z};
  };
  for (const auto& c : white_models()) {
    INFO(c.name);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 a = random_dir(), b = random_dir();
      const double fab = c.f(a, b), fba = c.f(b, a);
      CHECK(fab >= 0.0);
      CHECK(std::isfinite(fab));
      CHECK(std::fabs(fab - fba) <= kRel * std::fabs(fab));
    }
    // Below the surface the BRDF is zero.
    CHECK(c.f({0.0, 0.6, -0.8}, {0.0, 0.0, 1.0}) == 0.0);
    CHECK(c.f({0.0, 0.0, 1.0}, {0.6, 0.0, -0.8}) == 0.0);
  }
}

TEST_CASE("white furnace: directional albedo never exceeds 1", "[brdf][models]") {
  for (const auto& c : white_models()) {
    const double bound = c.name.rfind("oren-nayar", 0) == 0 ? 1.0 + kOrenNayarGain : 1.0;
    for (const double theta : {0.0, 0.4, 0.8, 1.2, 1.45, 0.5 * kPi}) {
      INFO(c.name << " theta_o " << theta);
      CHECK(albedo(c.f, view(theta), c.rule) <= bound + c.tol);
    }
  }
}

TEST_CASE("albedo at normal incidence equals the albedo parameter", "[brdf][models]") {
  // Closed forms: Lambert rho; modified Phong k_s [Lafortune-Willems]; Blinn-Phong k_s with
  // the normalisation derived in models.h; Oren-Nayar at sigma = 0 is Lambert.
  const Vec3 n{0.0, 0.0, 1.0};
  for (const auto& c : white_models()) {
    if (c.name.rfind("ggx", 0) == 0 || c.name == "oren-nayar 1" || c.name == "oren-nayar 0.2") continue;
    INFO(c.name);
    CHECK(std::fabs(albedo(c.f, n, c.rule) - 1.0) <= c.tol);
  }
  const Brdf half_phong = [](Vec3 i, Vec3 o) { return phong(i, o, {20.0, 0.5}); };
  CHECK(std::fabs(albedo(half_phong, n, kRule) - 0.5) <= kRuleTol);
  const Brdf on0 = [](Vec3 i, Vec3 o) { return oren_nayar(i, o, {0.0, 0.7}); };
  CHECK(std::fabs(albedo(on0, view(0.9), kRule) - 0.7) <= kRuleTol);
  CHECK(lambert({0.0, 0.0, 1.0}, {0.6, 0.0, 0.8}, {0.5}) == 0.5 / kPi);
}

TEST_CASE("GGX: normalised D and closed-form albedos", "[brdf][models][ggx]") {
  // The integral of D(h) cos(theta_h) over the hemisphere is 1 for every alpha.
  for (const double alpha : {0.05, 0.3, 1.0}) {
    const HemisphereRule fine{alpha < 0.1 ? 256 : 32, 8, 64};
    const double total = hemisphere_integral([&](Vec3 h) { return ggx_d(h.z, alpha) * h.z; }, fine);
    INFO("alpha " << alpha);
    CHECK(std::fabs(total - 1.0) <= kRuleTol);
  }
  // alpha = 1, F0 = 1, normal view: D = 1/pi, Lambda_o = 0, G2 = 2 mu / (1 + mu), so
  // the albedo is the integral over mu of mu / (1 + mu) = 1 - ln 2.
  const Brdf rough = [](Vec3 i, Vec3 o) { return ggx(i, o, {1.0, 1.0}); };
  CHECK(std::fabs(albedo(rough, {0.0, 0.0, 1.0}, kRule) - (1.0 - std::log(2.0))) <= kRuleTol);
  // Exactly grazing view, F0 = 1: with height-correlated masking G2 -> G1(w_o) as
  // Lambda_o -> infinity, and the visible normals of a grazing view all reflect above the
  // horizon, so the albedo is the projected-area identity's 1. The integrand jumps where
  // w_i = -w_o meets the horizon, so the product rule converges as h^2 there (measured:
  // 2.1e-3, 5.4e-4, 1.4e-4 for 1x, 2x, 4x the nodes); Richardson's extrapolation of the 1x and
  // 2x rules, R2 + (R2 - R1) / 3, is within 1e-5 of the limit.
  constexpr double kExtrapolatedTol = 1e-4;
  const HemisphereRule twice{64, 8, 512};
  for (const double alpha : {0.3, 1.0}) {
    const Brdf f = [alpha](Vec3 i, Vec3 o) { return ggx(i, o, {alpha, 1.0}); };
    const double r1 = albedo(f, {1.0, 0.0, 0.0}, kRule), r2 = albedo(f, {1.0, 0.0, 0.0}, twice);
    INFO("alpha " << alpha << ": " << r1 << ", " << r2);
    CHECK(std::fabs(r2 + (r2 - r1) / 3.0 - 1.0) <= kExtrapolatedTol);
  }
  CHECK(ggx_alpha_from_roughness(0.5) == 0.25);
  // Schlick: at normal view and normal light h = z, w_o . h = 1, F = F0.
  CHECK(std::fabs(ggx({0, 0, 1}, {0, 0, 1}, {0.3, 0.04}) /
                      ggx({0, 0, 1}, {0, 0, 1}, {0.3, 1.0}) - 0.04) <= 1e-15);
}

}  // namespace t_unit_brdf_models_test
