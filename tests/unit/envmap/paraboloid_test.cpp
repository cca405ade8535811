// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cmath>

#include "core/constants.h"
#include "envmap/paraboloid.h"

namespace t_unit_envmap_paraboloid_test {

using namespace shbake::envmap;
using shbake::Vec3;

TEST_CASE("paraboloid map and its inverse round-trip over the hemisphere", "[envmap][paraboloid]") {
  for (int i = 0; i < 400; ++i) {
    const double theta = 0.5 * shbake::kPi * (i % 20 + 0.5) / 20.0, phi = 0.7 + 0.31 * i;
    const Vec3 d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
    const ParaboloidSt st = dir_to_paraboloid(d);
    CHECK(st.s * st.s + st.t * st.t <= 1.0 + 1e-15);
    const Vec3 back = paraboloid_to_dir(st);
    CHECK(shbake::length(back - d) <= 1e-15);
  }
  CHECK(paraboloid_to_dir({0, 0}) == Vec3{0, 0, 1});
  CHECK(shbake::length(paraboloid_to_dir({1, 0}) - Vec3{1, 0, 0}) <= 1e-16);
  CHECK(shbake::length(paraboloid_to_dir({3, 4}) - Vec3{0.6, 0.8, 0}) <= 1e-16);  // clamped to the rim
}

TEST_CASE("paraboloid texel centres: +s right, +t up", "[envmap][paraboloid]") {
  const ParaboloidSt a = paraboloid_texel_centre(0, 0, 4);
  CHECK(a.s == -0.75);
  CHECK(a.t == 0.75);
  const ParaboloidSt b = paraboloid_texel_centre(3, 3, 4);
  CHECK(b.s == 0.75);
  CHECK(b.t == -0.75);
  CHECK_FALSE(paraboloid_texel_inside(0, 0, 8));
  CHECK(paraboloid_texel_inside(3, 4, 8));
}

TEST_CASE("paraboloid Jacobian integrates to 2 pi over the unit disk", "[envmap][paraboloid]") {
  // In polar form the integral is 2 pi times the integral over r in [0, 1] of
  // 4 r / (1 + r^2)^2, which is [-2 / (1 + r^2)] from 0 to 1 = 1: exactly 2 pi. A midpoint
  // rule in r with 20000 steps is accurate to ~1e-9 for this smooth integrand.
  const int n = 20000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) / n;
    sum += paraboloid_jacobian({r, 0.0}) * r / n;
  }
  CHECK(std::fabs(sum * shbake::kTwoPi - shbake::kTwoPi) <= 1e-8);
}

}  // namespace t_unit_envmap_paraboloid_test
