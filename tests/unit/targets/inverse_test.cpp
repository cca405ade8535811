// SPDX-License-Identifier: MIT
// The inverses of the engine targets' transforms (targets::irradiance_from_engine,
// light_from_engine and the direction forms of targets/lights.h), which `shbake verify`
// reads target files back with: forward then inverse is the identity for every target at
// random coefficients, lights and directions.
//
// Tolerance: 1e-14 relative to the largest coefficient (or 1e-14 absolute for unit
// vectors). The forward transform is one change_frame quadrature (18 nodes at lmax 2, 72
// at lmax 5, each a product of two basis values: rounding ~1e-15 of the largest term) and
// one multiplication by the engine factor; the inverse one division and one
// multiplication: a few 1e-16 each, ten times below the bar.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/constants.h"
#include "sh/irradiance.h"
#include "support/sphere.h"
#include "targets/frame.h"
#include "targets/lights.h"
#include "targets/targets.h"

namespace t_unit_targets_inverse_test {

using shbake::Vec3;
using shbake::sh::ShCoeffs;
using shbake::targets::Target;

namespace {

constexpr double kRoundTrip = 1e-14;

ShCoeffs random_coeffs(int lmax, std::uint64_t seed) {
  ShCoeffs c(lmax, 3);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (double& v : c.data()) v = u(rng);
  return c;
}

double max_abs(const ShCoeffs& c) {
  double m = 0.0;
  for (double v : c.data()) m = std::max(m, std::fabs(v));
  return m;
}

void check_close(const ShCoeffs& got, const ShCoeffs& expected, const std::string& what) {
  REQUIRE(got.lmax() == expected.lmax());
  const double scale = max_abs(expected);
  for (int i = 0; i < got.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) {
      INFO(what << " coefficient " << i << " channel " << ch);
      CHECK(std::fabs(got(i, ch) - expected(i, ch)) <= kRoundTrip * scale);
    }
  }
}

void check_unit(Vec3 got, Vec3 expected, const std::string& what) {
  INFO(what << ": (" << got.x << ", " << got.y << ", " << got.z << ") against (" << expected.x << ", " << expected.y
            << ", " << expected.z << ")");
  CHECK(shbake::length(got - expected) <= kRoundTrip);
}

struct Case {
  Target target;
  int lmax;
  bool divide_by_pi;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& info : shbake::targets::all_targets()) {
    const int top = info.target == Target::native ? 6 : info.max_lmax;
    for (int lmax = info.target == Target::directx ? 1 : 0; lmax <= top; ++lmax) {
      out.push_back({info.target, lmax, false});
      if (info.honours_divide_by_pi) out.push_back({info.target, lmax, true});
    }
  }
  return out;
}

}  // namespace

TEST_CASE("irradiance_from_engine inverts convert for every target, lmax and scale", "[targets][verify]") {
  std::uint64_t seed = 1;
  for (const Case& c : cases()) {
    const std::string name(shbake::targets::target_info(c.target).name);
    const std::string what = name + " lmax " + std::to_string(c.lmax) + (c.divide_by_pi ? " /pi" : "");
    shbake::targets::TargetInput in;
    in.radiance = random_coeffs(c.lmax, seed++);
    in.divide_by_pi = c.divide_by_pi;
    const auto data = shbake::targets::convert(c.target, in);
    // The engine's numbers back to E_lm in the engine frame: A_l times the radiance convert
    // re-expressed there (bands of the stored lmax that the input did not have are 0).
    const ShCoeffs e = shbake::targets::irradiance_from_engine(c.target, data.coeffs, c.divide_by_pi);
    ShCoeffs expected(data.coeffs.lmax(), 3);
    const ShCoeffs from_radiance = shbake::sh::irradiance_from_radiance(data.radiance);
    for (int i = 0; i < from_radiance.size(); ++i) {
      for (int ch = 0; ch < 3; ++ch) expected(i, ch) = from_radiance(i, ch);
    }
    check_close(e, expected, what + " (engine frame)");
    // And into shbake's frame: the irradiance of the input itself.
    ShCoeffs base_expected(data.coeffs.lmax(), 3);
    const ShCoeffs input_e = shbake::sh::irradiance_from_radiance(in.radiance);
    for (int i = 0; i < input_e.size(); ++i) {
      for (int ch = 0; ch < 3; ++ch) base_expected(i, ch) = input_e(i, ch);
    }
    check_close(shbake::targets::change_frame(e, transpose(data.frame)), base_expected, what + " (base frame)");
  }
}

TEST_CASE("engine numbers survive irradiance_from_engine and the forward factors", "[targets][verify]") {
  // The other way round: any numbers an engine stores (0 where A_l = 0, odd l > 1) map
  // to E_lm and back to the same numbers.
  for (const Case& c : cases()) {
    if (c.target == Target::native) continue;
    const int stored = shbake::targets::target_info(c.target).max_lmax == 2 ? 2 : c.lmax;
    ShCoeffs numbers = random_coeffs(stored, 99 + static_cast<std::uint64_t>(stored));
    const std::vector<double> a = shbake::sh::lambert_coefficients(stored);
    for (int i = 0; i < numbers.size(); ++i) {
      if (a[static_cast<std::size_t>(shbake::sh::degree_of_index(i))] == 0.0) {
        for (int ch = 0; ch < 3; ++ch) numbers(i, ch) = 0.0;
      }
    }
    const ShCoeffs e = shbake::targets::irradiance_from_engine(c.target, numbers, c.divide_by_pi);
    ShCoeffs back(stored, 3);
    for (int i = 0; i < numbers.size(); ++i) {
      const double al = a[static_cast<std::size_t>(shbake::sh::degree_of_index(i))];
      const double f = shbake::targets::engine_factor(c.target, i, c.divide_by_pi);
      for (int ch = 0; ch < 3; ++ch) back(i, ch) = al == 0.0 ? 0.0 : f * (e(i, ch) / al);
    }
    check_close(back, numbers, std::string(shbake::targets::target_info(c.target).name));
  }
}

TEST_CASE("light_from_engine inverts engine_light for every target", "[targets][verify][sun]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.01, 50.0);
  const auto dirs = shbake::test::random_dirs(20, 11);
  for (const auto& info : shbake::targets::all_targets()) {
    for (const double data_scale : {1.0, 1.0 / shbake::kPi}) {
      for (const Vec3 d : dirs) {
        shbake::envmap::LightRecord rec;
        rec.direction = d;
        rec.irradiance = {u(rng), u(rng), u(rng)};
        rec.angular_radius = 0.004 * u(rng);
        const double half = std::sin(0.5 * rec.angular_radius);
        rec.solid_angle = shbake::kFourPi * half * half;
        const auto back =
            shbake::targets::light_from_engine(info.target, data_scale, shbake::targets::engine_light(info.target, data_scale, rec));
        check_unit(back.direction, rec.direction, std::string(info.name) + " direction");
        for (std::size_t c = 0; c < 3; ++c) CHECK(back.irradiance[c] == Approx(rec.irradiance[c]).epsilon(kRoundTrip));
        CHECK(back.angular_radius == rec.angular_radius);
        CHECK(back.solid_angle == Approx(rec.solid_angle).epsilon(kRoundTrip));
        // engine_light's record of the radius: r = 2 asin(sqrt(solid angle / 4 pi)).
        CHECK(2 * std::asin(std::sqrt(back.solid_angle / shbake::kFourPi)) == Approx(rec.angular_radius).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("the light direction forms invert: Euler angles, rotators, quaternions", "[targets][verify][sun]") {
  auto dirs = shbake::test::random_dirs(200, 5);
  // The poles, where the angles lose one degree of freedom.
  dirs.insert(dirs.end(), {Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}, Vec3{1, 0, 0}});
  for (const Vec3 d : dirs) {
    check_unit(shbake::targets::to_light_from_unity_euler(shbake::targets::unity_euler_degrees(d)), d, "unity");
    check_unit(shbake::targets::to_light_from_unreal_rotator(shbake::targets::unreal_rotator_degrees(d)), d, "unreal");
    check_unit(shbake::targets::to_light_from_godot_euler(shbake::targets::godot_euler_degrees(d)), d, "godot");
    check_unit(shbake::targets::z_turned_by(shbake::targets::rotation_from_z(d)), d, "glTF quaternion");
  }
}

TEST_CASE("srgb_decode inverts srgb_encode on [0, 1]", "[targets][verify]") {
  for (int k = 0; k <= 1000; ++k) {
    const double x = k / 1000.0;
    CHECK(shbake::targets::srgb_decode(shbake::targets::srgb_encode(x)) == Approx(x).margin(1e-15).epsilon(1e-14));
  }
  // The published breakpoints: 0.04045 encoded is 0.0031308 linear (to the 1e-7 they are given to).
  CHECK(shbake::targets::srgb_decode(0.04045) == Approx(0.0031308).epsilon(1e-4));
  CHECK(shbake::targets::srgb_decode(0.5) == Approx(0.21404114048223255).epsilon(1e-15));
}

}  // namespace t_unit_targets_inverse_test
