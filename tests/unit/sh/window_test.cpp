// SPDX-License-Identifier: MIT
// Windows, the minimum over the sphere and the non-negative window search (src/sh/window.h,
// src/sh/sphere_min.h) against closed forms, Parseval-free quadrature and dense grids.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "sh/basis.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "sh/sphere_min.h"
#include "sh/window.h"
#include "support/sphere.h"

namespace t_unit_sh_window_test {

using shbake::Exec;
using shbake::Vec3;
using shbake::sh::ShCoeffs;
using shbake::sh::WindowKind;
using shbake::sh::WindowSpec;

namespace {

constexpr double kPi = shbake::kPi;

// Minimum of every channel on an nlat x nlon grid of cell centres (the acceptance grid of
// the issue is 181 x 360), by plain evaluation.
std::vector<double> grid_min(const ShCoeffs& f, int nlat, int nlon) {
  std::vector<double> best(static_cast<std::size_t>(f.channels()), std::numeric_limits<double>::infinity());
  const shbake::sh::Basis basis(f.lmax());
  std::vector<double> scratch(static_cast<std::size_t>(basis.size())), out(best.size());
  for (int i = 0; i < nlat; ++i) {
    const double theta = kPi * (i + 0.5) / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double phi = 2 * kPi * (j + 0.5) / nlon;
      shbake::sh::evaluate(f, basis, {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)},
                           scratch, out);
      for (std::size_t c = 0; c < best.size(); ++c) best[c] = std::min(best[c], out[c]);
    }
  }
  return best;
}

// The l <= 2 irradiance of a unit delta light at w0 (minimum E_2(-8/15) = -0.03958).
ShCoeffs delta_irradiance(Vec3 w0, int lmax) {
  ShCoeffs l(lmax, 1);
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  basis.eval(w0, y);
  for (int i = 0; i < l.size(); ++i) l(i, 0) = y[static_cast<std::size_t>(i)];
  return shbake::sh::irradiance_from_radiance(l);
}

}  // namespace

TEST_CASE("window weights follow their closed forms", "[sh][window]") {
  const int lmax = 4;
  auto h = shbake::sh::window_weights({WindowKind::hann, 3.0, -1}, lmax);
  CHECK(h[0] == 1.0);
  CHECK(h[1] == Approx(0.75));                       // (1 + cos(pi/3)) / 2
  CHECK(h[2] == Approx(0.25));                       // (1 + cos(2 pi/3)) / 2
  CHECK(h[3] == 0.0);
  h = shbake::sh::window_weights({WindowKind::lanczos, 0.0, -1}, lmax);  // w = lmax + 1 = 5
  CHECK(h[2] == Approx(std::sin(2 * kPi / 5) / (2 * kPi / 5)));
  h = shbake::sh::window_weights({WindowKind::sinc4, 4.0, -1}, lmax);
  CHECK(h[2] == Approx(std::pow(std::sin(kPi / 2) / (kPi / 2), 4)));  // (2/pi)^4
  CHECK(h[4] == 0.0);
  h = shbake::sh::window_weights({WindowKind::gaussian, 0.0, -1}, lmax);  // t = 1/20
  CHECK(h[4] == Approx(std::exp(-1.0)));
  CHECK(h[1] == Approx(std::exp(-2.0 / 20)));
  h = shbake::sh::window_weights({WindowKind::none, 0.0, -1}, lmax);
  for (double v : h) CHECK(v == 1.0);
  CHECK_THROWS_AS(shbake::sh::window_weights({WindowKind::hann, -1.0, -1}, lmax), shbake::Error);
}

TEST_CASE("the window's RMS change matches a quadrature of the difference", "[sh][window]") {
  // Gauss-Legendre (lmax + 1 nodes) x (2 lmax + 2) azimuths integrates (f_w - f)^2 exactly.
  ShCoeffs f(4, 2);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& v : f.data()) v = u(rng);
  const auto h = shbake::sh::window_weights({WindowKind::hann, 0.0, -1}, 4);
  ShCoeffs g = f;
  shbake::sh::scale_bands(g, h);
  const auto rms = shbake::sh::window_rms_change(f, h);
  const auto q = shbake::test::gauss_legendre(5);
  for (int c = 0; c < 2; ++c) {
    long double sum = 0;
    for (std::size_t i = 0; i < q.x.size(); ++i) {
      const double s = std::sqrt(1 - q.x[i] * q.x[i]);
      for (int k = 0; k < 10; ++k) {
        const double phi = 2 * kPi * (k + 0.5) / 10;
        const Vec3 d{s * std::cos(phi), s * std::sin(phi), q.x[i]};
        const double diff = shbake::sh::evaluate(g, d)[static_cast<std::size_t>(c)] - shbake::sh::evaluate(f, d)[static_cast<std::size_t>(c)];
        sum += q.w[i] * (2 * kPi / 10) * diff * diff;
      }
    }
    CHECK(rms[static_cast<std::size_t>(c)] == Approx(std::sqrt(static_cast<double>(sum) / (4 * kPi))).epsilon(1e-12));
  }
}

TEST_CASE("sphere_minimum finds E_2's minimum of a delta light and beats a dense grid", "[sh][window]") {
  // Closed form: E_2(t) is least at t = -8/15 with value 1/4 - 4/15 + (5/32)(3 (8/15)^2 - 1).
  const Vec3 w0 = shbake::normalize(Vec3{0.2, 0.9, -0.4});
  const ShCoeffs e = delta_irradiance(w0, 2);
  const double t = -8.0 / 15.0;
  const double expected = 0.25 + t / 2 + (5.0 / 32.0) * (3 * t * t - 1);
  const auto m = shbake::sh::sphere_minimum(e, Exec{2});
  CHECK(m[0].value == Approx(expected).epsilon(1e-9));
  CHECK(shbake::dot(m[0].direction, w0) == Approx(t).margin(1e-4));  // flat along t: position is looser

  // A random degree-8 function: the refined minimum is at most the minimum of a 4x denser
  // plain grid (the grid only samples the continuous function) and is a local minimum:
  // every neighbour 1e-3 rad away is higher.
  ShCoeffs f(8, 3);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& v : f.data()) v = u(rng);
  const auto mins = shbake::sh::sphere_minimum(f, Exec{1});
  const auto dense = grid_min(f, 4 * shbake::sh::minimum_grid_rows(8), 8 * shbake::sh::minimum_grid_rows(8));
  for (int c = 0; c < 3; ++c) {
    CHECK(mins[static_cast<std::size_t>(c)].value <= dense[static_cast<std::size_t>(c)] + 1e-12);
    const Vec3 d = mins[static_cast<std::size_t>(c)].direction;
    const Vec3 a = shbake::normalize(shbake::cross(std::fabs(d.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}, d));
    const Vec3 b = shbake::cross(d, a);
    for (int k = 0; k < 8; ++k) {
      const double ang = 2 * kPi * k / 8;
      const Vec3 nb = shbake::normalize(d + 1e-3 * std::cos(ang) * a + 1e-3 * std::sin(ang) * b);
      CHECK(shbake::sh::evaluate(f, nb)[static_cast<std::size_t>(c)] > mins[static_cast<std::size_t>(c)].value);
    }
    CHECK(shbake::sh::evaluate(f, mins[static_cast<std::size_t>(c)].direction)[static_cast<std::size_t>(c)] ==
          mins[static_cast<std::size_t>(c)].value);
  }
  // Identical for any thread count (a min of exactly computed values).
  const auto again = shbake::sh::sphere_minimum(f, Exec{3});
  for (int c = 0; c < 3; ++c) CHECK(again[static_cast<std::size_t>(c)].value == mins[static_cast<std::size_t>(c)].value);
}

TEST_CASE("the nonnegative window makes E >= 0 and is as small as the search resolves", "[sh][window]") {
  for (int lmax : {2, 4, 8}) {
    INFO("lmax " << lmax);
    const ShCoeffs e = delta_irradiance(shbake::normalize(Vec3{0.3, -0.2, 0.9}), lmax);
    REQUIRE(grid_min(e, 181, 360)[0] < 0);
    const auto w = shbake::sh::nonnegative_window(e, Exec{2});
    CHECK(w.needed);
    ShCoeffs g = e;
    shbake::sh::scale_bands(g, w.weights);
    CHECK(grid_min(g, 181, 360)[0] >= 0.0);
    CHECK(shbake::sh::sphere_minimum(g, Exec{1})[0].value >= 0.0);
    // A visibly smaller window (s reduced by 5 %) leaves a negative lobe.
    ShCoeffs smaller = e;
    shbake::sh::scale_bands(smaller, shbake::sh::sinc4_weights(w.s * 0.95, lmax));
    CHECK(shbake::sh::sphere_minimum(smaller, Exec{1})[0].value < 0.0);
    // Deterministic for any thread count.
    CHECK(shbake::sh::nonnegative_window(e, Exec{1}).s == w.s);
  }
  // Already non-negative: nothing to do.
  ShCoeffs positive(2, 1);
  positive(0, 0) = 1.0;
  positive(2, 0) = 0.1;
  const auto none = shbake::sh::nonnegative_window(positive, Exec{1});
  CHECK_FALSE(none.needed);
  for (double v : none.weights) CHECK(v == 1.0);
  // A negative mean cannot be windowed away.
  ShCoeffs negative(2, 1);
  negative(0, 0) = -1.0;
  CHECK_THROWS_AS(shbake::sh::nonnegative_window(negative, Exec{1}), shbake::Error);
  // Above the searchable degree the search refuses.
  CHECK_THROWS_AS(shbake::sh::nonnegative_window(ShCoeffs(shbake::sh::kMaxMinimumLmax + 1, 1), Exec{1}), shbake::Error);
}

}  // namespace t_unit_sh_window_test
