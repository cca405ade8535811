// SPDX-License-Identifier: MIT
// Irradiance representations (src/sh/representation.h, ambient_cube.h, sphere_samples.h,
// representation_error.h) against closed forms: a constant map, a linear map
// L(w) = 1 + w . d and a single directional light of unit irradiance at normal incidence,
// for every representation.
//
// Inputs are analytic radiance coefficients: constant c gives L_00 = 2 sqrt(pi) c; w . d gives
// L_1m = (4 pi / 3) Y_1m(d); a unit delta at d gives L_lm = Y_lm(d). Expectations are in
// t = n . d. Tolerances: pointwise values are sums of at most 81 terms of size <= 2 in
// double (about 100 u of the result), so 1e-13 absolute on values of order 1 (1e-12 on
// order pi); least-squares fits on the sample grid are exact integrals up to the rounding
// of 8192-term sums (~1e-12), so 1e-10.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/constants.h"
#include "core/error.h"
#include "sh/ambient_cube.h"
#include "sh/basis.h"
#include "sh/representation.h"
#include "sh/representation_error.h"
#include "sh/sphere_min.h"
#include "sh/sphere_samples.h"
#include "support/sphere.h"

namespace t_unit_sh_representation_test {

using shbake::Vec3;
using shbake::sh::IrradianceRepresentation;
using shbake::sh::RepresentationBasis;
using shbake::sh::RepresentationSpec;
using shbake::sh::ShCoeffs;

namespace {

constexpr double kPi = shbake::kPi;

ShCoeffs delta_radiance(Vec3 d, int lmax) {
  ShCoeffs l(lmax, 1);
  std::vector<double> y(static_cast<std::size_t>(l.size()));
  shbake::sh::Basis(lmax).eval(d, y);
  for (int i = 0; i < l.size(); ++i) l(i, 0) = y[static_cast<std::size_t>(i)];
  return l;
}

ShCoeffs constant_radiance(double c, int lmax) {
  ShCoeffs l(lmax, 1);
  l(0, 0) = 2.0 * std::sqrt(kPi) * c;
  return l;
}

// L(w) = 1 + w . d.
ShCoeffs linear_radiance(Vec3 d, int lmax) {
  ShCoeffs l = constant_radiance(1.0, lmax);
  const ShCoeffs y = delta_radiance(d, 1);
  for (int i = 1; i < 4; ++i) l(i, 0) = 4.0 * kPi / 3.0 * y(i, 0);
  return l;
}

// The exact irradiance of each map at t = n . d.
double delta_e(double t) { return std::max(t, 0.0); }
double linear_e(double t) { return kPi + 2.0 * kPi / 3.0 * t; }

IrradianceRepresentation build(const std::string& name, const ShCoeffs& radiance,
                               const shbake::sh::SphereSamples* samples = nullptr,
                               const std::vector<double>& irradiance = {}) {
  shbake::sh::RepresentationInput in;
  in.radiance = &radiance;
  in.luminance_weights = {1.0};
  in.samples = samples;
  in.irradiance = irradiance;
  return shbake::sh::build_representation(shbake::sh::parse_representation(name), in);
}

double eval1(const IrradianceRepresentation& rep, Vec3 n) {
  double out = 0.0;
  shbake::sh::evaluate(rep, n, std::span(&out, 1));
  return out;
}

// Ambient cube of a map symmetric about +z whose exact irradiance is p0 + p1 z on the upper
// and q0 + q1 |z| on the lower hemisphere: by symmetry C(+-X) = C(+-Y) = alpha, C(+Z) =
// beta, C(-Z) = gamma, and the L2 problem over the sphere reduces to z uniform in [-1, 1]
// with E = alpha (1 - z^2) + (beta or gamma) z^2; its 3 x 3 normal equations hold the
// exact moments of (1 - z^2) and z on [0, 1].
std::array<double, 3> cube_closed_form(double p0, double p1, double q0, double q1) {
  const double m[3][3] = {{16.0 / 15, 2.0 / 15, 2.0 / 15}, {2.0 / 15, 1.0 / 5, 0.0}, {2.0 / 15, 0.0, 1.0 / 5}};
  double b[3] = {p0 * 2 / 3 + p1 / 4 + q0 * 2 / 3 + q1 / 4, p0 / 3 + p1 / 4, q0 / 3 + q1 / 4};
  // Cramer's rule.
  auto det = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det(m);
  std::array<double, 3> x{};
  for (int k = 0; k < 3; ++k) {
    double a[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a[i][j] = j == k ? b[i] : m[i][j];
    }
    x[static_cast<std::size_t>(k)] = det(a) / d;
  }
  return x;
}

std::vector<double> samples_of(const shbake::sh::SphereSamples& s, double (*e)(double), Vec3 d) {
  std::vector<double> v;
  for (const Vec3 n : s.dirs) v.push_back(e(shbake::dot(n, d)));
  return v;
}

}  // namespace

TEST_CASE("the sample grid has unit normals and weights summing to 4 pi, exact on the cube products",
          "[sh][representation]") {
  const auto s = shbake::sh::sphere_samples(64);
  REQUIRE(s.size() == 64u * 128u);
  double sum = 0.0, x4_pos = 0.0, x2y2_quadrant = 0.0, z3_upper = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3 n = s.dirs[k];
    CHECK(std::fabs(shbake::dot(n, n) - 1.0) < 1e-15);
    sum += s.weights[k];
    if (n.x > 0) x4_pos += s.weights[k] * std::pow(n.x, 4);
    if (n.x > 0 && n.y > 0) x2y2_quadrant += s.weights[k] * n.x * n.x * n.y * n.y;
    if (n.z > 0) z3_upper += s.weights[k] * n.z * n.z * n.z;
  }
  // Exact integrals: 4 pi; x^4 over x > 0 is 2 pi / 5; x^2 y^2 over a quadrant is
  // (4 pi / 15) / 4; z^3 over the upper hemisphere is pi / 2. Rounding of 8192 terms.
  CHECK(sum == Approx(4 * kPi).epsilon(1e-13));
  CHECK(x4_pos == Approx(2 * kPi / 5).epsilon(1e-12));
  CHECK(x2y2_quadrant == Approx(kPi / 15).epsilon(1e-12));
  CHECK(z3_upper == Approx(kPi / 2).epsilon(1e-12));
  CHECK_THROWS_AS(shbake::sh::sphere_samples(7), shbake::Error);
}

TEST_CASE("representation names round-trip and count floats", "[sh][representation]") {
  for (const auto& spec : shbake::sh::default_representations(4, true)) {
    const std::string name = shbake::sh::representation_name(spec);
    INFO(name);
    CHECK(shbake::sh::parse_representation(name) == spec);
  }
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("l1")) == 4);
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("l1-hazel")) == 4);
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("zh3-hallucinated+sun")) == 4);
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("zh3")) == 5);
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("ambient-cube")) == 6);
  CHECK(shbake::sh::basis_floats(shbake::sh::parse_representation("l2+sun+nonneg")) == 9);
  for (const char* bad : {"", "l", "l9", "l-1", "zh3+nonneg", "l2+nonneg+sun", "l2+sun+sun", "cube", "l2+"}) {
    INFO(bad);
    CHECK_THROWS_AS(shbake::sh::parse_representation(bad), shbake::Error);
  }
}

TEST_CASE("every representation of a constant map is exact", "[sh][representation]") {
  const auto samples = shbake::sh::sphere_samples(16);
  const double c = 0.7, e = kPi * c;
  const ShCoeffs l = constant_radiance(c, 4);
  const std::vector<double> ref(samples.size(), e);
  for (const auto& spec : shbake::sh::default_representations(4, false)) {
    if (spec.window != shbake::sh::WindowKind::none) continue;  // windows keep band 0 only
    const std::string name = shbake::sh::representation_name(spec);
    INFO(name);
    const IrradianceRepresentation rep = build(name, l, &samples, ref);
    for (const Vec3 n : shbake::test::random_dirs(50, 3)) CHECK(std::fabs(eval1(rep, n) - e) < 1e-12);
    const auto err = shbake::sh::measure_error(rep, samples, ref, 1e-3, {});
    CHECK(err.worst() < 1e-12);
  }
}

TEST_CASE("representations of a single directional light follow their closed forms", "[sh][representation]") {
  const Vec3 d = shbake::normalize(Vec3{0.3, -0.5, 0.8});
  const ShCoeffs l = delta_radiance(d, 4);
  const double y00 = 0.5 / std::sqrt(kPi), y20 = std::sqrt(5 / (16 * kPi));
  const double rho = std::sqrt(3.0);  // |L_1| / L_00 of a delta
  const double z_hallucinated = y00 * (0.08 * rho + 0.6 * rho * rho);
  struct Case {
    const char* name;
    double (*expected)(double t, double zh);
  };
  const Case cases[] = {
      {"l0", [](double, double) { return 0.25; }},
      {"l1", [](double t, double) { return 0.25 + 0.5 * t; }},
      {"l2", [](double t, double) { return 0.25 + 0.5 * t + 5.0 / 32 * (3 * t * t - 1); }},
      // ZH3 of a lobe zonal about its own L1 axis is the whole l = 2 band.
      {"zh3", [](double t, double) { return 0.25 + 0.5 * t + 5.0 / 32 * (3 * t * t - 1); }},
      {"zh3-hallucinated", [](double t, double zh) { return 0.25 + 0.5 * t + zh * (3 * t * t - 1); }},
      // Hazel with r = 1: p = 3, a = 0, E = e0 4 q^3 with e0 = 1/4.
      {"l1-hazel", [](double t, double) { return std::pow((1 + t) / 2, 3); }},
      // l4 adds A_4 (9 / 4 pi) P_4(t), A_4 = -pi / 24.
      {"l4", [](double t, double) {
         const double p4 = (35 * t * t * t * t - 30 * t * t + 3) / 8;
         return 0.25 + 0.5 * t + 5.0 / 32 * (3 * t * t - 1) - 9.0 / 96 * p4;
       }},
  };
  const double zh = kPi / 4 * z_hallucinated * y20;
  for (const Case& cs : cases) {
    INFO(cs.name);
    const IrradianceRepresentation rep = build(cs.name, l);
    if (std::string(cs.name).rfind("zh3", 0) == 0) CHECK(shbake::dot(rep.axis, d) == Approx(1.0).epsilon(1e-15));
    for (const Vec3 n : shbake::test::random_dirs(200, 11)) {
      const double t = shbake::dot(n, d);
      CHECK(std::fabs(eval1(rep, n) - cs.expected(t, zh)) < 1e-13);
    }
  }
  // Hazel's reconstruction is exact at the light and opposite it, and never negative.
  const IrradianceRepresentation hazel = build("l1-hazel", l);
  CHECK(eval1(hazel, d) == Approx(1.0).epsilon(1e-14));
  CHECK(std::fabs(eval1(hazel, -1.0 * d)) < 1e-15);
}

TEST_CASE("representations of a linear map follow their closed forms", "[sh][representation]") {
  const Vec3 d = shbake::normalize(Vec3{-0.2, 0.9, 0.1});
  const ShCoeffs l = linear_radiance(d, 4);
  for (const char* exact : {"l1", "l2", "l3", "zh3"}) {
    INFO(exact);
    const IrradianceRepresentation rep = build(exact, l);
    for (const Vec3 n : shbake::test::random_dirs(100, 5)) CHECK(std::fabs(eval1(rep, n) - linear_e(shbake::dot(n, d))) < 1e-12);
  }
  // Hazel: e0 = pi, |e1| = 2 pi / 3, r = 1/3, p = 5/3, a = 1/2.
  const IrradianceRepresentation hazel = build("l1-hazel", l);
  // Hallucinated ZH3: rho = |L_1| / L_00 = (4 pi / 3) sqrt(3 / 4 pi) / (2 sqrt(pi)) = 1 / sqrt(3).
  const IrradianceRepresentation zh3h = build("zh3-hallucinated", l);
  const double rho = 1 / std::sqrt(3.0), l00 = 2 * std::sqrt(kPi);
  const double zh = kPi / 4 * l00 * (0.08 * rho + 0.6 * rho * rho) * std::sqrt(5 / (16 * kPi));
  for (const Vec3 n : shbake::test::random_dirs(100, 6)) {
    const double t = shbake::dot(n, d);
    CHECK(std::fabs(eval1(hazel, n) - kPi * (0.5 + 0.5 * (8.0 / 3) * std::pow((1 + t) / 2, 5.0 / 3))) < 1e-12);
    CHECK(std::fabs(eval1(zh3h, n) - (linear_e(t) + zh * (3 * t * t - 1))) < 1e-12);
  }
}

TEST_CASE("the ambient cube least-squares fit matches its closed form", "[sh][representation]") {
  const auto s = shbake::sh::sphere_samples(64);
  const Vec3 z{0, 0, 1};
  struct Case {
    const char* what;
    double (*e)(double);
    double p0, p1, q0, q1;
  };
  const Case cases[] = {
      {"directional light along +z", delta_e, 0, 1, 0, 0},
      {"linear map along +z", linear_e, kPi, 2 * kPi / 3, kPi, -2 * kPi / 3},
  };
  for (const Case& cs : cases) {
    INFO(cs.what);
    const auto cube = shbake::sh::fit_ambient_cube(s, samples_of(s, cs.e, z), 1);
    const auto x = cube_closed_form(cs.p0, cs.p1, cs.q0, cs.q1);
    for (int f = 0; f < 4; ++f) CHECK(std::fabs(cube.colour(f, 0) - x[0]) < 1e-10);
    CHECK(std::fabs(cube.colour(4, 0) - x[1]) < 1e-10);
    CHECK(std::fabs(cube.colour(5, 0) - x[2]) < 1e-10);
  }
  // The light's solution in closed form: alpha = 3/32, beta = 19/16, gamma = -1/16.
  const auto x = cube_closed_form(0, 1, 0, 0);
  CHECK(x[0] == Approx(3.0 / 32));
  CHECK(x[1] == Approx(19.0 / 16));
  CHECK(x[2] == Approx(-1.0 / 16));
  // A function in the cube's span is recovered exactly.
  const double colours[6] = {1.0, 2.0, 0.5, 0.25, 3.0, 0.1};
  std::vector<double> v;
  for (const Vec3 n : s.dirs) {
    std::array<double, 6> b{};
    shbake::sh::ambient_cube_basis(n, b);
    double e = 0;
    for (int f = 0; f < 6; ++f) e += b[static_cast<std::size_t>(f)] * colours[f];
    v.push_back(e);
  }
  const auto cube = shbake::sh::fit_ambient_cube(s, v, 1);
  for (int f = 0; f < 6; ++f) CHECK(std::fabs(cube.colour(f, 0) - colours[f]) < 1e-12);
}

TEST_CASE("the measured error of a representation follows the closed form at the samples",
          "[sh][representation]") {
  const auto s = shbake::sh::sphere_samples(32);
  const Vec3 z{0, 0, 1};
  const ShCoeffs l = delta_radiance(z, 2);
  const std::vector<double> ref = samples_of(s, delta_e, z);
  const IrradianceRepresentation l1 = build("l1", l);
  const auto err = shbake::sh::measure_error(l1, s, ref, 1e-3, {});
  // Expected, from the closed form at each sample: E_1 = 1/4 + t/2 against max(t, 0).
  double max_rel = 0, max_peak = 0, min_e = 1e300, rms = 0, wsum = 0, peak = 0;
  for (const Vec3 n : s.dirs) peak = std::max(peak, delta_e(n.z));
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = s.dirs[k].z, e = 0.25 + 0.5 * t, r = delta_e(t);
    const double rel = std::fabs(e - r) / std::max(r, 1e-3 * peak);
    max_rel = std::max(max_rel, rel);
    max_peak = std::max(max_peak, std::fabs(e - r) / peak);
    min_e = std::min(min_e, e);
    rms += s.weights[k] * rel * rel;
    wsum += s.weights[k];
  }
  CHECK(err.max_relative[0] == Approx(max_rel).epsilon(1e-12));
  CHECK(err.max_over_peak[0] == Approx(max_peak).epsilon(1e-12));
  CHECK(err.minimum[0] == Approx(min_e).epsilon(1e-12));
  CHECK(err.rms_relative[0] == Approx(std::sqrt(rms / wsum)).epsilon(1e-12));
  // Over the sphere the L1 error of a light is 1/4 of its peak and the minimum -1/4; the
  // grid's rows stop short of the poles and the equator by its outermost node.
  CHECK(err.max_over_peak[0] == Approx(0.25).margin(0.01));
  CHECK(err.minimum[0] == Approx(-0.25).margin(0.01));
  // Identical for any thread count.
  shbake::Exec four;
  four.threads = 4;
  const auto again = shbake::sh::measure_error(l1, s, ref, 1e-3, four);
  CHECK(again.max_relative == err.max_relative);
  CHECK(again.rms_relative == err.rms_relative);
}

TEST_CASE("a representation with an extracted light adds it as a clamped cosine", "[sh][representation]") {
  const Vec3 d = shbake::normalize(Vec3{1, 1, 1});
  const ShCoeffs sky = constant_radiance(0.5, 2);
  shbake::sh::RepresentationInput in;
  in.radiance = &sky;
  in.luminance_weights = {1.0};
  in.lights = {{d, {2.0}}};
  const auto rep = shbake::sh::build_representation(shbake::sh::parse_representation("l1+sun"), in);
  CHECK(rep.floats() == 4 + 4);
  for (const Vec3 n : shbake::test::random_dirs(50, 9)) {
    CHECK(std::fabs(eval1(rep, n) - (0.5 * kPi + 2.0 * std::max(0.0, shbake::dot(n, d)))) < 1e-13);
  }
}

}  // namespace t_unit_sh_representation_test
