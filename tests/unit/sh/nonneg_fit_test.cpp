// SPDX-License-Identifier: MIT
// The non-negative least-squares fit (src/sh/nonneg_fit.h): the cone projection against a
// closed form and the KKT conditions, and the fit on a 1e5 sun over a black ground, whose
// plain degree-2 irradiance goes negative, against an independent dense evaluation and
// against the smallest non-negative sinc^4 window.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/constants.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "sh/nonneg_fit.h"
#include "sh/sphere_samples.h"
#include "sh/window.h"
#include "support/sphere.h"

namespace t_unit_sh_nonneg_fit_test {

using shbake::Vec3;
using shbake::sh::ShCoeffs;

namespace {

constexpr double kPi = shbake::kPi;

// Sky of radiance 1 over the upper hemisphere, black below, and a sun of radiance 1e5 in a
// disc of 0.2665 degrees radius at 30 degrees elevation treated as a delta of the same flux:
// L_00 = sqrt(pi), L_10 = sqrt(3 pi) / 2 (the hemisphere; its l = 2 moment is 0) plus
// flux Y_lm(d). Channel 1 is the same map at a tenth of the sun.
ShCoeffs sun_irradiance() {
  const double radius = 0.2665 * kPi / 180;
  const double flux = 1e5 * 2 * kPi * (1 - std::cos(radius));
  const Vec3 d{std::cos(kPi / 6), 0.0, std::sin(kPi / 6)};
  std::vector<double> y(9);
  shbake::sh::Basis(2).eval(d, y);
  ShCoeffs l(2, 2);
  for (int c = 0; c < 2; ++c) {
    const double f = c == 0 ? flux : 0.1 * flux;
    for (int i = 0; i < 9; ++i) l(i, c) = f * y[static_cast<std::size_t>(i)];
    l(0, c) += std::sqrt(kPi);
    l(2, c) += std::sqrt(3 * kPi) / 2;
  }
  return shbake::sh::irradiance_from_radiance(l);
}

std::vector<double> channel(const ShCoeffs& e, int c) {
  std::vector<double> v;
  for (int i = 0; i < e.size(); ++i) v.push_back(e(i, c));
  return v;
}

}  // namespace

TEST_CASE("the cone projection of a point is its nearest feasible point", "[sh][nonneg]") {
  // {x : x_1 >= 0, x_2 >= 0}: the projection clamps; with x_1 + x_2 >= 0 as well it is
  // the closed-form projection onto a half-plane when that is the binding constraint.
  const std::vector<double> box = {1, 0, 0, 1};
  const auto p = shbake::sh::project_onto_cone(std::vector<double>{1.0, -2.0}, box);
  CHECK(p.x[0] == Approx(1.0).epsilon(1e-15));
  CHECK(std::fabs(p.x[1]) < 1e-15);
  CHECK(p.multipliers[0] == 0.0);
  CHECK(p.multipliers[1] == Approx(2.0).epsilon(1e-15));
  const std::vector<double> half = {1, 1};
  const auto h = shbake::sh::project_onto_cone(std::vector<double>{3.0, -5.0}, half);
  CHECK(h.x[0] == Approx(4.0).epsilon(1e-15));  // (3, -5) + 1 (1, 1)
  CHECK(h.x[1] == Approx(-4.0).epsilon(1e-15));
  const auto inside = shbake::sh::project_onto_cone(std::vector<double>{0.5, 0.5}, box);
  CHECK(inside.x == std::vector<double>{0.5, 0.5});
  CHECK_THROWS_AS(shbake::sh::project_onto_cone(std::vector<double>{1.0, 2.0}, std::vector<double>{1.0}),
                  shbake::Error);
}

TEST_CASE("the cone projection of a sun's irradiance satisfies the KKT conditions", "[sh][nonneg]") {
  const ShCoeffs e = sun_irradiance();
  const auto samples = shbake::sh::sphere_samples(64);
  const shbake::sh::Basis basis(2);
  std::vector<double> rows(samples.size() * 9);
  for (std::size_t k = 0; k < samples.size(); ++k) basis.eval(samples.dirs[k], std::span(rows).subspan(9 * k, 9));
  for (int c = 0; c < 2; ++c) {
    INFO("channel " << c);
    const std::vector<double> ec = channel(e, c);
    const auto p = shbake::sh::project_onto_cone(ec, rows);
    // Scale: |e| (the irradiance coefficients reach ~1e0..1e1); every check is relative to
    // it, at 1e-12: sums of 9 products, and the multipliers' sum of up to 8192 terms.
    double scale = 0;
    for (double v : ec) scale = std::max(scale, std::fabs(v));
    std::vector<double> stationarity = ec;
    int active = 0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const double lambda = p.multipliers[k];
      REQUIRE(lambda >= 0.0);  // dual feasibility
      double bx = 0;
      for (std::size_t i = 0; i < 9; ++i) bx += rows[9 * k + i] * p.x[i];
      CHECK(bx >= -1e-12 * scale);                   // primal feasibility
      CHECK(std::fabs(lambda * bx) <= 1e-12 * scale * scale);  // complementary slackness
      for (std::size_t i = 0; i < 9; ++i) stationarity[i] += lambda * rows[9 * k + i];
      active += lambda > 0;
    }
    for (std::size_t i = 0; i < 9; ++i) CHECK(std::fabs(stationarity[i] - p.x[i]) <= 1e-12 * scale);  // x = e + B^T lambda
    CHECK(active >= 1);
    CHECK(active <= 9);
  }
}

TEST_CASE("the non-negative fit of a 1e5 sun is >= 0 everywhere and closer than the window", "[sh][nonneg]") {
  const ShCoeffs e = sun_irradiance();
  const shbake::Exec exec;
  const auto fit = shbake::sh::nonnegative_fit(e, {}, exec);
  REQUIRE(fit.needed);
  for (int c = 0; c < 2; ++c) {
    INFO("channel " << c);
    CHECK(fit.min_before[static_cast<std::size_t>(c)] < 0.0);  // the plain fit rings below zero
    CHECK(fit.min_after[static_cast<std::size_t>(c)] >= 0.0);
  }
  // Independent check: 200 000 random directions evaluated with sh::evaluate. The margin
  // of 1e-7 of the mean irradiance (~1.6) is far above the rounding of a 9-term sum.
  double lowest = 1e300;
  for (const Vec3 n : shbake::test::random_dirs(200000, 21)) {
    const auto v = shbake::sh::evaluate(fit.coeffs, n);
    lowest = std::min({lowest, v[0], v[1]});
  }
  CHECK(lowest >= 0.0);
  // The fit is the L2-nearest non-negative function (up to the margin), so it changes the
  // irradiance less than the smallest non-negative sinc^4 window does.
  const auto window = shbake::sh::nonnegative_window(e, exec);
  const auto change = shbake::sh::window_rms_change(e, window.weights);
  for (std::size_t c = 0; c < 2; ++c) {
    INFO("channel " << c << ": fit " << fit.rms_change[c] << ", window " << change[c]);
    CHECK(fit.rms_change[c] > 0.0);
    CHECK(fit.rms_change[c] < change[c]);
  }
  // A non-negative input is returned unchanged.
  ShCoeffs sky(2, 1);
  sky(0, 0) = std::sqrt(kPi) * kPi;
  const auto same = shbake::sh::nonnegative_fit(sky, {}, exec);
  CHECK_FALSE(same.needed);
  CHECK(same.coeffs == sky);
  // Identical for any thread count.
  shbake::Exec four;
  four.threads = 4;
  CHECK(shbake::sh::nonnegative_fit(e, {}, four).coeffs == fit.coeffs);
  ShCoeffs high(shbake::sh::kMaxNonNegativeFitLmax + 1, 1);
  CHECK_THROWS_AS(shbake::sh::nonnegative_fit(high, {}, exec), shbake::Error);
}

TEST_CASE("the non-negative fit of irradiance bands keeps the odd bands above 1 at 0", "[sh][nonneg]") {
  // The sun of sun_irradiance() at lmax 4 (its radiance bands 3 and 4 from the delta).
  const double radius = 0.2665 * kPi / 180;
  const double flux = 1e5 * 2 * kPi * (1 - std::cos(radius));
  const Vec3 d{std::cos(kPi / 6), 0.0, std::sin(kPi / 6)};
  std::vector<double> y(25);
  shbake::sh::Basis(4).eval(d, y);
  ShCoeffs l(4, 1);
  for (int i = 0; i < 25; ++i) l(i, 0) = flux * y[static_cast<std::size_t>(i)];
  l(0, 0) += std::sqrt(kPi);
  l(2, 0) += std::sqrt(3 * kPi) / 2;
  const ShCoeffs e = shbake::sh::irradiance_from_radiance(l);  // band 3 is 0 (A_3 = 0)
  const shbake::Exec exec;
  shbake::sh::NonNegativeFitOptions held;
  held.bands = shbake::sh::FitBands::irradiance;
  const auto fit = shbake::sh::nonnegative_fit(e, held, exec);
  const auto free = shbake::sh::nonnegative_fit(e, {}, exec);
  REQUIRE(fit.needed);
  for (int i = 9; i < 16; ++i) CHECK(fit.coeffs(i, 0) == 0.0);
  CHECK(fit.min_after[0] >= 0.0);
  // Independent check of both fits at 200 000 random normals (see the test above for why
  // no tolerance is needed).
  double lowest = 1e300, lowest_free = 1e300;
  for (const Vec3 n : shbake::test::random_dirs(200000, 22)) {
    lowest = std::min(lowest, shbake::sh::evaluate(fit.coeffs, n)[0]);
    lowest_free = std::min(lowest_free, shbake::sh::evaluate(free.coeffs, n)[0]);
  }
  CHECK(lowest >= 0.0);
  CHECK(lowest_free >= 0.0);
  // Three nested feasible sets: the free fit's is the largest, the window's result (band
  // scaling keeps band 3 at 0) lies in the held one, so the changes are ordered (the
  // margin, 1e-7 of the mean, is far below their gaps).
  const auto window = shbake::sh::nonnegative_window(e, exec);
  const double window_change = shbake::sh::window_rms_change(e, window.weights)[0];
  INFO("free " << free.rms_change[0] << ", held " << fit.rms_change[0] << ", window " << window_change);
  CHECK(free.rms_change[0] <= fit.rms_change[0]);
  CHECK(fit.rms_change[0] < window_change);
  // A held band that is not 0 is a caller's error.
  ShCoeffs odd = e;
  odd(12, 0) = 1.0;
  CHECK_THROWS_AS(shbake::sh::nonnegative_fit(odd, held, exec), shbake::Error);
}

}  // namespace t_unit_sh_nonneg_fit_test
