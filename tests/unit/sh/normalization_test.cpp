// SPDX-License-Identifier: MIT
// sh/normalization.h against the textbook polynomials of each normalisation (l <= 2) and
// the log-gamma form of the factorial ratio (high degrees).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/vec3.h"
#include "sh/basis.h"
#include "sh/normalization.h"

namespace t_unit_sh_normalization_test {

using shbake::Vec3;
using shbake::sh::BasisConvention;
using shbake::sh::Normalization;
using shbake::sh::ShCoeffs;
using shbake::sh::sh_index;

namespace {

// The unnormalised real functions P_l^|m|(cos theta) cos(m phi) / sin(|m| phi) (no
// Condon-Shortley phase) for l <= 2 in index order, as polynomials of the unit vector:
// P_1^1 = sin theta, P_2^1 = 3 cos theta sin theta, P_2^2 = 3 sin^2 theta.
std::array<double, 9> unnormalized(Vec3 d) {
  const double x = d.x, y = d.y, z = d.z;
  return {1.0, y, z, x, 6 * x * y, 3 * y * z, (3 * z * z - 1) / 2, 3 * x * z, 3 * (x * x - y * y)};
}

// Schmidt semi-normalised: sqrt(2 (l-m)! / (l+m)!) times the above for m != 0.
std::array<double, 9> schmidt(Vec3 d) {
  const double x = d.x, y = d.y, z = d.z, r3 = std::sqrt(3.0);
  return {1.0, y, z, x, r3 * x * y, r3 * y * z, (3 * z * z - 1) / 2, r3 * x * z, r3 / 2 * (x * x - y * y)};
}

// 4 pi ("fully normalised" in geodesy): sqrt(2l + 1) times Schmidt.
std::array<double, 9> four_pi(Vec3 d) {
  std::array<double, 9> s = schmidt(d);
  for (int i = 1; i < 9; ++i) s[static_cast<std::size_t>(i)] *= std::sqrt(i < 4 ? 3.0 : 5.0);
  return s;
}

int order_of(int i) {
  const int l = i < 1 ? 0 : i < 4 ? 1 : 2;
  return i - l * (l + 1);
}

}  // namespace

TEST_CASE("to_native_basis: a function in each normalisation and phase keeps its values",
          "[sh][normalization]") {
  struct Case {
    Normalization n;
    std::array<double, 9> (*basis)(Vec3);
  };
  const std::vector<Case> cases{{Normalization::unnormalized, unnormalized},
                                {Normalization::schmidt, schmidt},
                                {Normalization::four_pi, four_pi}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const shbake::sh::Basis native(2);
  for (const Case& c : cases) {
    for (const bool cs : {false, true}) {
      ShCoeffs given(2, 2);
      for (double& v : given.data()) v = u(rng);
      ShCoeffs converted = given;
      REQUIRE(shbake::sh::to_native_basis(converted, BasisConvention{c.n, cs}) == -1);
      for (int k = 0; k < 50; ++k) {
        const Vec3 d = normalize(Vec3{u(rng), u(rng), u(rng)});
        const std::array<double, 9> foreign = c.basis(d);
        std::array<double, 9> y{};
        native.eval(d, y);
        for (int ch = 0; ch < 2; ++ch) {
          double expected = 0, got = 0, scale = 0;
          for (int i = 0; i < 9; ++i) {
            const double sign = cs && order_of(i) % 2 != 0 ? -1.0 : 1.0;
            expected += given(i, ch) * sign * foreign[static_cast<std::size_t>(i)];
            got += converted(i, ch) * y[static_cast<std::size_t>(i)];
            scale += std::fabs(given(i, ch) * foreign[static_cast<std::size_t>(i)]);
          }
          // Nine terms of size <= scale, each rounded a few times: 1e-14 of the scale.
          CHECK(std::fabs(got - expected) <= 1e-14 * scale);
        }
      }
    }
  }
}

TEST_CASE("to_native_basis: orthonormal without the phase is the identity, bit for bit", "[sh][normalization]") {
  ShCoeffs c(3, 1);
  for (int i = 0; i < c.size(); ++i) c(i, 0) = 0.1 * i - 0.7;
  const ShCoeffs before = c;
  CHECK(shbake::sh::to_native_basis(c, {}) == -1);
  CHECK(c == before);
  // The phase alone flips exactly the odd orders.
  REQUIRE(shbake::sh::to_native_basis(c, BasisConvention{Normalization::orthonormal, true}) == -1);
  for (int l = 0; l <= 3; ++l) {
    for (int m = -l; m <= l; ++m) {
      const int i = sh_index(l, m);
      CHECK(c(i, 0) == (m % 2 != 0 ? -before(i, 0) : before(i, 0)));
    }
  }
}

TEST_CASE("to_native_basis: unnormalised factors at high degree match the log-gamma form",
          "[sh][normalization]") {
  // k_lm = sqrt(4 pi / (2l + 1) * (l + m)! / ((l - m)! (2 - delta_m0))); at l = 150 the
  // largest, m = l, is 2.5e306, still a double.
  const int lmax = 150;
  ShCoeffs c(lmax, 1);
  for (double& v : c.data()) v = 1.0;
  REQUIRE(shbake::sh::to_native_basis(c, BasisConvention{Normalization::unnormalized, false}) == -1);
  for (const int l : {1, 17, 100, 150}) {
    for (const int m : {0, 1, l / 2, l}) {
      const long double log_k = 0.5L * (std::lgamma(static_cast<long double>(l + m + 1)) -
                                        std::lgamma(static_cast<long double>(l - m + 1)) +
                                        std::log(4.0L * std::numbers::pi_v<long double> / (2 * l + 1)) -
                                        (m == 0 ? 0.0L : std::log(2.0L)));
      INFO("l " << l << " m " << m);
      // lgamma in long double is good to ~1e-19 of a log up to 710: the two agree to
      // rounding; 1e-14 leaves room for the ~l roundings of the running product.
      const double expected = static_cast<double>(std::exp(log_k));
      CHECK(c(sh_index(l, m), 0) == Approx(expected).epsilon(1e-14));
      CHECK(c(sh_index(l, -m), 0) == Approx(expected).epsilon(1e-14));
    }
  }
  // At lmax 2800, sqrt(5600!) is about 1e9350: a coefficient of 1 cannot be converted.
  ShCoeffs big(2800, 1);
  big(sh_index(2800, 2800), 0) = 1.0;
  CHECK(shbake::sh::to_native_basis(big, BasisConvention{Normalization::unnormalized, false}) ==
        sh_index(2800, 2800));
  // A factor beyond double is applied exactly when the result is one: at (200, 200) k is
  // about 1e433, and 1e-300 becomes about 1e133.
  ShCoeffs tiny(200, 1);
  tiny(sh_index(200, 200), 0) = 1e-300;
  REQUIRE(shbake::sh::to_native_basis(tiny, BasisConvention{Normalization::unnormalized, false}) == -1);
  const long double log_k = 0.5L * (std::lgamma(401.0L) + std::log(4.0L * std::numbers::pi_v<long double> / 401) -
                                    std::log(2.0L));
  CHECK(tiny(sh_index(200, 200), 0) == Approx(static_cast<double>(std::exp(log_k) * 1e-300L)).epsilon(1e-14));
}

}  // namespace t_unit_sh_normalization_test
