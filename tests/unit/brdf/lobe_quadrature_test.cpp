// SPDX-License-Identifier: MIT
// The lobe quadrature (src/brdf/lobe_quadrature.h) against closed forms and the independent
// normal-frame product rule of tests/support/hemisphere.h.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "brdf/cosine_sh_sum.h"
#include "brdf/lobe_quadrature.h"
#include "core/constants.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/coeffs.h"
#include "support/hemisphere.h"
#include "support/zonal.h"

namespace t_unit_brdf_lobe_quadrature_test {

using shbake::kPi;
using shbake::Vec3;
using namespace shbake::brdf;
using shbake::sh::sh_index;
namespace t = shbake::test;

namespace {

Vec3 view(double theta, double phi = 0.0) {
  if (theta >= 0.5 * kPi) return {std::cos(phi), std::sin(phi), 0.0};
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

const double kSqrtFourPi = std::sqrt(4.0 * kPi);

}  // namespace

TEST_CASE("Phong at normal incidence: zonal coefficients in closed form", "[brdf][quadrature]") {
  // g = (n + 2) / (2 pi) u^(n + 1) about z, so B_l0 = 2 pi sqrt((2l + 1) / (4 pi))
  // (n + 2) / (2 pi) * integral of u^(n + 1) P_l(u) over [0, 1], B_lm = 0 for m != 0.
  const QuadratureOptions q;  // tolerance 1e-6: the promise checked here
  for (const int n : {1, 8, 40}) {
    const Material m(PhongParams{static_cast<double>(n), 1.0});
    const int lmax = 10;
    const LobeProjection p = LobeProjector(m, lmax, q).project({0.0, 0.0, 1.0});
    REQUIRE(p.converged);
    for (int l = 0; l <= lmax; ++l) {
      const double expect = static_cast<double>(
          std::sqrt((2.0L * l + 1) / (4 * kPi)) * (n + 2) * t::legendre_moment(n + 1, l));
      for (int mm = -l; mm <= l; ++mm) {
        INFO("n " << n << " l " << l << " m " << mm);
        const double got = p.coeffs[static_cast<std::size_t>(shbake::sh::sh_index(l, mm))];
        CHECK(std::fabs(got - (mm == 0 ? expect : 0.0)) <= q.tolerance);
      }
    }
  }
}

TEST_CASE("2 sqrt(pi) B_00 is the directional albedo of an independent integration",
          "[brdf][quadrature]") {
  // Reference: the normal-frame product rule, 4x finer than models_test's (accurate to 1e-7
  // for these lobes and views, measured against 4x finer still). The library's error is at
  // most its tolerance on B_00, i.e. 2 sqrt(pi) 1e-6 on the albedo.
  const t::HemisphereRule fine{128, 8, 1024};
  const QuadratureOptions q;
  const double tol = kSqrtFourPi * q.tolerance + 1e-7;
  const std::vector<std::pair<std::string, Material>> materials{
      {"ggx 0.3", Material(GgxParams{0.3, 0.04})},
      {"ggx 0.1", Material(GgxParams{0.1, 1.0})},
      {"blinn-phong 50", Material(BlinnPhongParams{50.0, 0.8})},
      {"phong 20", Material(PhongParams{20.0, 1.0})},
      {"oren-nayar 0.5", Material(OrenNayarParams{0.5, 0.9})},
  };
  for (const auto& [name, m] : materials) {
    const LobeProjector projector(m, 2, q);
    for (const double theta : {0.0, 0.6, 1.2, 1.45}) {
      const Vec3 wo = view(theta, 0.4);
      double f = 0.0;
      const double ref = t::hemisphere_integral(
          [&](Vec3 wi) {
            m.eval(wi, wo, std::span<double>(&f, 1));
            return f * wi.z;
          },
          fine);
      const LobeProjection p = projector.project(wo);
      INFO(name << " theta_o " << theta);
      CHECK(p.converged);
      CHECK(std::fabs(kSqrtFourPi * p.coeffs[0] - ref) <= tol);
    }
  }
}

TEST_CASE("every B_lm matches the independent product rule", "[brdf][quadrature]") {
  // The same reference with Y_lm from sh::Basis, l <= 6, at views off the symmetry plane.
  const t::HemisphereRule fine{128, 8, 1024};
  const QuadratureOptions q;
  const Material m(GgxParams{0.3, 1.0});
  const int lmax = 6;
  const LobeProjector projector(m, lmax, q);
  for (const double theta : {0.3, 1.0}) {
    const Vec3 wo = view(theta, -2.0);
    double f = 0.0;
    const std::vector<double> ref = t::hemisphere_projection(
        [&](Vec3 wi) {
          m.eval(wi, wo, std::span<double>(&f, 1));
          return f * wi.z;
        },
        lmax, fine);
    const LobeProjection p = projector.project(wo);
    for (std::size_t i = 0; i < ref.size(); ++i) {
      INFO("theta_o " << theta << " i " << i);
      CHECK(std::fabs(p.coeffs[i] - ref[i]) <= q.tolerance + 1e-7);
    }
  }
}

TEST_CASE("the quadrature's error estimate bounds its true error", "[brdf][quadrature]") {
  // Truth: the same quadrature refined far beyond (tolerance 1e-13); the default result must
  // be within its tolerance of it, at views up to the horizon (the hardest case for the
  // half-vector and horizon structure).
  QuadratureOptions q;
  QuadratureOptions tight;
  tight.tolerance = 1e-13;
  tight.max_level = 16;
  const std::vector<Material> materials{
      Material(GgxParams{0.15, 1.0}), Material(BlinnPhongParams{200.0, 1.0}),
      Material(PhongParams{60.0, 1.0}), Material(OrenNayarParams{1.0, 1.0}),
      Material(LambertParams{0.5})};
  for (const auto& m : materials) {
    const LobeProjector coarse(m, 8, q), truth(m, 8, tight);
    for (const double theta : {0.0, 0.9, 1.4, 1.52, 1.5607, 0.5 * kPi}) {
      const Vec3 wo = view(theta, 1.1);
      const LobeProjection a = coarse.project(wo), b = truth.project(wo);
      INFO(m.name() << " theta_o " << theta << " estimate " << a.error_estimate);
      REQUIRE(a.converged);
      double err = 0.0;
      for (std::size_t i = 0; i < a.coeffs.size(); ++i) err = std::fmax(err, std::fabs(a.coeffs[i] - b.coeffs[i]));
      CHECK(err <= q.tolerance);
      CHECK(err <= a.error_estimate + 1e-15);
      CHECK(std::fabs(a.norm2[0] - b.norm2[0]) <= q.tolerance * b.norm2[0]);
    }
  }
}

TEST_CASE("lobe projector rejects bad options", "[brdf][quadrature]") {
  const Material m(LambertParams{1.0});
  QuadratureOptions q;
  CHECK_THROWS_AS(LobeProjector(m, -1, q), shbake::Error);
  CHECK_THROWS_AS(LobeProjector(m, 129, q), shbake::Error);
  q.tolerance = 0.0;
  CHECK_THROWS_AS(LobeProjector(m, 2, q), shbake::Error);
  q.tolerance = 1e-6;
  q.max_level = 0;
  CHECK_THROWS_AS(LobeProjector(m, 2, q), shbake::Error);
}

TEST_CASE("the batched m >= 0 sums equal sh::Basis sums", "[brdf][quadrature][symmetry]") {
  // Independent: sh::Basis (exponent-carrying recurrence, hard-coded polynomials up to
  // l = 4). 37 points leave a partial batch. Tolerance 1e-13: |w| <= 1, |Y_lm| <= 2.6 at
  // l <= 40, 37 terms, each rounded to ~1e-16 relative.
  for (const int lmax : {0, 1, 4, 5, 16, 40}) {
    for (const int channels : {1, 3}) {
      const shbake::sh::Basis basis(lmax);
      CosineShSum sum(lmax, channels);
      std::vector<double> expect(static_cast<std::size_t>(basis.size() * channels), 0.0), y(static_cast<std::size_t>(basis.size()));
      for (int p = 0; p < 37; ++p) {
        const double theta = 0.05 + 3.0 * p / 37.0, phi = 0.7 * p - 2.0;
        const Vec3 d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
        const std::array<double, 3> w{std::cos(p * 1.3), 0.5 - 0.01 * p, 0.25};
        sum.add(d, w);
        basis.eval(d, y);
        for (std::size_t i = 0; i < y.size(); ++i) {
          for (std::size_t c = 0; c < static_cast<std::size_t>(channels); ++c) expect[i * static_cast<std::size_t>(channels) + c] += w[c] * y[i];
        }
      }
      std::vector<double> got(expect.size(), -1.0);
      sum.finish(got);
      for (int l = 0; l <= lmax; ++l) {
        for (int m = -l; m <= l; ++m) {
          for (int c = 0; c < channels; ++c) {
            const auto k = static_cast<std::size_t>(sh_index(l, m) * channels + c);
            INFO("lmax " << lmax << " l " << l << " m " << m << " c " << c);
            CHECK(std::fabs(got[k] - (m < 0 ? 0.0 : expect[k])) <= 1e-13);
          }
        }
      }
    }
  }
}

TEST_CASE("the mirror-symmetric projection equals the direct one at any azimuth",
          "[brdf][quadrature][symmetry]") {
  // project() integrates phi' over [0, pi] at the view's elevation and turns the result to
  // its azimuth; project_direct() integrates the full range at the view itself. Both stop
  // within the tolerance of the converged integral, so they agree to twice it.
  const QuadratureOptions q;
  for (const Material& m : {Material(GgxParams{0.3, 0.04}), Material(PhongParams{30.0, 1.0}),
                            Material(OrenNayarParams{0.8, 1.0}), Material(LambertParams{0.7})}) {
    const LobeProjector projector(m, 6, q);
    for (const double theta : {0.0, 0.7, 1.3, 0.5 * kPi}) {
      for (const double phi : {0.0, 2.4, -0.9, kPi}) {
        const Vec3 wo = view(theta, phi);
        const LobeProjection a = projector.project(wo), b = projector.project_direct(wo);
        for (std::size_t i = 0; i < a.coeffs.size(); ++i) {
          INFO(m.name() << " theta " << theta << " phi " << phi << " i " << i);
          CHECK(std::fabs(a.coeffs[i] - b.coeffs[i]) <= 2.0 * q.tolerance);
        }
        CHECK(std::fabs(a.norm2[0] - b.norm2[0]) <= 2.0 * q.tolerance * b.norm2[0]);
        // Half the integrand evaluations at the same level (the mirrored nodes; only a
        // node on the horizon could fall on one side of it and not the other).
        if (a.level == b.level) CHECK(static_cast<double>(a.points) <= 0.51 * static_cast<double>(b.points));
      }
    }
  }
}

}  // namespace t_unit_brdf_lobe_quadrature_test
