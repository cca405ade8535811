// SPDX-License-Identifier: MIT
// Irradiance SH (src/sh/irradiance.h) against closed forms, Funk-Hecke quadrature, a
// long-double product form, the delta-light closed form E_2(t) and the basis itself.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "core/constants.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "sh/basis.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "support/sphere.h"

namespace t_unit_sh_irradiance_test {

using shbake::Vec3;
using shbake::sh::Basis;
using shbake::sh::ShCoeffs;
using shbake::sh::sh_index;

namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

ShCoeffs random_coeffs(int lmax, int channels, std::uint64_t seed) {
  ShCoeffs c(lmax, channels);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : c.data()) v = u(rng);
  return c;
}

// E_2(t) for a unit delta light: sum_{l<=2} (2l+1)/(4 pi) A_l P_l(t) in closed form
// (docs/numerics.md#band-limit-error).
double e2_closed_form(double t) { return 0.25 + t / 2 + (5.0 / 32.0) * (3 * t * t - 1); }

}  // namespace

TEST_CASE("A_l matches its exact values and Funk-Hecke quadrature", "[sh][irradiance]") {
  const std::vector<double> a = shbake::sh::lambert_coefficients(60);
  // Exact rational multiples of pi (derived from the closed form, docs/numerics.md#clamped-cosine).
  const double pi = shbake::kPi;
  const std::vector<std::pair<int, double>> exact = {
      {0, pi}, {1, 2 * pi / 3}, {2, pi / 4}, {4, -pi / 24}, {6, pi / 64}, {8, -pi / 128},
      {10, 7 * pi / 1536}, {12, -3 * pi / 1024}};
  for (const auto& [l, v] : exact) {
    INFO("l = " << l);
    CHECK(a[static_cast<std::size_t>(l)] == Approx(v).epsilon(1e-15));
  }
  for (int l = 3; l <= 59; l += 2) CHECK(a[static_cast<std::size_t>(l)] == 0.0);

  // A_l = 2 pi * integral_0^1 t P_l(t) dt; a 64-point Gauss rule on [0, 1] is exact for the
  // polynomial t P_l (degree <= 61), so the two agree to rounding of ~60 terms: 1e-13.
  constexpr double kQuadratureTolerance = 1e-13;
  const auto q = shbake::test::gauss_legendre(64);
  for (int l = 0; l <= 60; ++l) {
    long double sum = 0;
    for (std::size_t i = 0; i < q.x.size(); ++i) {
      const long double t = (q.x[i] + 1.0L) / 2;
      sum += q.w[i] / 2 * t * shbake::test::legendre(l, t);
    }
    INFO("l = " << l);
    CHECK(std::fabs(a[static_cast<std::size_t>(l)] - static_cast<double>(2 * kPiL * sum)) <= kQuadratureTolerance);
  }
}

TEST_CASE("A_l stays finite up to lmax 2800 and matches the product form", "[sh][irradiance]") {
  // Reference: g_l = prod_{k=1}^{l/2} (l/2 + k) / (4k) in long double (its partial products
  // reach ~1e175 at l = 2800, far inside long double's range). The library's recurrence
  // rounds twice per step, ~1400 steps: a few 1e-13 relative at worst; 1e-12 allowed.
  constexpr double kRelTolerance = 1e-12;
  const int lmax = shbake::sh::kMaxLmax;
  const std::vector<double> a = shbake::sh::lambert_coefficients(lmax);
  for (int l = 2; l <= lmax; l += 2) {
    long double g = 1;
    for (int k = 1; k <= l / 2; ++k) g *= static_cast<long double>(l / 2 + k) / (4.0L * k);
    const long double sign = (l / 2 - 1) % 2 == 0 ? 1 : -1;
    const long double ref = sign * 2 * kPiL * g / ((l + 2.0L) * (l - 1.0L));
    const double got = a[static_cast<std::size_t>(l)];
    REQUIRE(std::isfinite(got));
    REQUIRE(got != 0.0);
    if (std::fabs(got - static_cast<double>(ref)) > kRelTolerance * std::fabs(static_cast<double>(ref))) {
      FAIL("l = " << l << ": " << got << " vs " << static_cast<double>(ref));
    }
  }
  // Asymptotically |A_l| ~ 2 pi sqrt(2 / (pi l)) / l^2: about 2.3e-8 at l = 2800.
  CHECK(std::fabs(a[2800]) == Approx(2 * shbake::kPi * std::sqrt(2 / (shbake::kPi * 2800)) / (2800.0 * 2800.0)).epsilon(2e-3));
}

TEST_CASE("c1..c5 are the closed forms to double precision", "[sh][irradiance]") {
  // The literals must be the correctly rounded closed forms: within 1 ulp of a long-double
  // evaluation.
  auto ulp_close = [](double got, long double ref) {
    return std::fabs(got - static_cast<double>(ref)) <= std::nextafter(std::fabs(got), 1e300) - std::fabs(got);
  };
  CHECK(ulp_close(shbake::sh::kRhC1, std::sqrt(15 * kPiL) / 16));
  CHECK(ulp_close(shbake::sh::kRhC2, std::sqrt(3 * kPiL) / 6));
  CHECK(ulp_close(shbake::sh::kRhC3, 3 * std::sqrt(5 * kPiL) / 16));
  CHECK(ulp_close(shbake::sh::kRhC4, std::sqrt(kPiL) / 2));
  CHECK(ulp_close(shbake::sh::kRhC5, std::sqrt(5 * kPiL) / 16));
}

TEST_CASE("n^T M n equals the coefficient sum to 1e-12", "[sh][irradiance]") {
  // M is built from the radiance with c1..c5 (RH eq. 12); the reference is the l <= 2 part of
  // E_lm = A_l L_lm evaluated with the basis. Both are sums of ~10 terms of size <= the
  // scale below, so rounding is ~1e-15 of it; the bar is 1e-12.
  constexpr double kTolerance = 1e-12;
  for (int input_lmax : {2, 5}) {
    const ShCoeffs radiance = random_coeffs(input_lmax, 3, 7 + static_cast<std::uint64_t>(input_lmax));
    ShCoeffs e2(2, 3);
    const ShCoeffs e = shbake::sh::irradiance_from_radiance(radiance);
    for (int i = 0; i < e2.size(); ++i) {
      for (int c = 0; c < 3; ++c) e2(i, c) = e(i, c);
    }
    for (const double scale : {1.0, 1.0 / shbake::kPi}) {
      for (int c = 0; c < 3; ++c) {
        const auto m = shbake::sh::irradiance_matrix(radiance, c, scale);
        for (int i = 0; i < 4; ++i) {
          for (int j = 0; j < 4; ++j) CHECK(m[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] == m[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)]);
        }
        for (const Vec3 n : shbake::test::random_dirs(500, 99)) {
          const double sum = scale * shbake::sh::evaluate(e2, n)[static_cast<std::size_t>(c)];
          double magnitude = 0;
          for (int i = 0; i < 9; ++i) magnitude += std::fabs(scale * e2(i, c));
          const double quad = shbake::sh::quadratic_form(m, n.x, n.y, n.z);
          if (std::fabs(quad - sum) > kTolerance * magnitude) {
            FAIL("lmax " << input_lmax << " channel " << c << ": " << quad << " vs " << sum);
          }
        }
      }
    }
  }
}

TEST_CASE("a delta light reproduces E_2(t) = 1/4 + t/2 + 5/32 (3t^2 - 1)", "[sh][irradiance]") {
  // A unit delta light at w0 has L_lm = Y_lm(w0). Rounding only: the terms are O(1), so
  // 1e-14 absolute.
  constexpr double kTolerance = 1e-14;
  const Vec3 w0 = shbake::normalize(Vec3{0.3, -0.5, 0.8});
  ShCoeffs radiance(2, 1);
  const Basis basis(2);
  std::vector<double> y(9);
  basis.eval(w0, y);
  for (int i = 0; i < 9; ++i) radiance(i, 0) = y[static_cast<std::size_t>(i)];
  const ShCoeffs e = shbake::sh::irradiance_from_radiance(radiance);
  const auto m = shbake::sh::irradiance_matrix(radiance, 0);
  for (const Vec3 n : shbake::test::random_dirs(200, 5)) {
    const double t = shbake::dot(n, w0);
    CHECK(std::fabs(shbake::sh::evaluate(e, n)[0] - e2_closed_form(t)) <= kTolerance);
    CHECK(std::fabs(shbake::sh::quadratic_form(m, n.x, n.y, n.z) - e2_closed_form(t)) <= kTolerance);
  }
  // Landmarks: E_2(1) = 1.0625, E_2(0) = 3/32, minimum -0.0396 at t = -8/15.
  CHECK(e2_closed_form(1) == Approx(1.0625));
  CHECK(e2_closed_form(0) == Approx(3.0 / 32));
  CHECK(shbake::sh::evaluate(e, w0)[0] == Approx(1.0625).epsilon(1e-14));
}

TEST_CASE("a map with one lit texel projects to a delta light with E_2(t)", "[sh][irradiance]") {
  // The projection of a single texel of radiance L is L dOmega Y_lm(d0) exactly (one term
  // per coefficient), so E must equal L dOmega E_2(n . d0) to rounding: 1e-14 relative.
  constexpr double kTolerance = 1e-14;
  const int w = 64, h = 32, tx = 40, ty = 9;
  std::vector<float> rgb(static_cast<std::size_t>(w * h * 3), 0.0f);
  const float value = 1000.0f;
  for (int c = 0; c < 3; ++c) rgb[static_cast<std::size_t>((ty * w + tx) * 3 + c)] = value;
  const shbake::envmap::LatLongLayout layout(w, h);
  shbake::envmap::ProjectOptions opt;
  opt.lmax = 2;
  shbake::envmap::Projector p(layout, opt);
  p.add_rows({0, h, rgb});
  const ShCoeffs e = shbake::sh::irradiance_from_radiance(p.result());
  std::vector<Vec3> dirs(static_cast<std::size_t>(w));
  std::vector<double> omega(static_cast<std::size_t>(w));
  layout.row_geometry(ty, dirs, omega);
  const Vec3 d0 = dirs[static_cast<std::size_t>(tx)];
  const double flux = value * omega[static_cast<std::size_t>(tx)];
  for (const Vec3 n : shbake::test::random_dirs(100, 11)) {
    const double expected = flux * e2_closed_form(shbake::dot(n, d0));
    for (double v : shbake::sh::evaluate(e, n)) CHECK(std::fabs(v - expected) <= kTolerance * flux);
  }
}

}  // namespace t_unit_sh_irradiance_test
