// SPDX-License-Identifier: MIT
// Projection with a rotation (ProjectOptions::rotation, --axes) against rotating the
// projected coefficients (sh/rotation.h).
//
// Two expectations:
//  * Projecting with directions re-expressed as Q A d computes sum_t L(t) Y(Q A d_t) dw_t;
//    Y_l(Q d) = sum_n D(Q)_ln Y_n(d) is an identity of the basis, so this equals
//    D(Q A) times the plain projection up to rounding, whatever the map holds.
//  * Projecting a map that holds the rotated function f(Q^T w) equals rotating the
//    projection of f within the quadrature error. Per coefficient that error is at most
//    tol = 1.25 (pi/H)^2/24 (2 lmax + 2) per unit coefficient of a band-limited function
//    (derived in tests/unit/envmap/project_test.cpp; it holds for any unit-norm function
//    of one band, since |Y o Q^T| obeys the same bound as |Y|). For f = sum_j c_j Y_j the
//    projection of the rotated map is off by at most sum |c_j| tol, and D times the
//    projection of f by at most sqrt(2l+1) sum |c_j| tol (a row of an orthogonal D has
//    l1 norm <= sqrt(2l+1)); their difference is within (1 + sqrt(2 lmax + 1)) sum|c| tol.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "core/constants.h"
#include "core/rotation.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "sh/basis.h"
#include "sh/rotation.h"
#include "support/maps.h"

namespace t_unit_envmap_project_rotation_test {

using namespace shbake;
using envmap::LatLongLayout;
using envmap::ProjectOptions;
using envmap::Projector;
using sh::ShCoeffs;
using test::render_latlong;
using test::Rgb;

namespace {

double quadrature_tolerance(int lmax, int height) {
  const double h = kPi / height;
  return 1.25 * (h * h / 24.0) * (2.0 * lmax + 2.0);
}

ShCoeffs project(const std::vector<float>& img, int w, int h, const ProjectOptions& opt) {
  const LatLongLayout layout(w, h);
  Projector p(layout, opt);
  p.add_rows({0, h, img});
  return p.result();
}

double max_abs(const ShCoeffs& c) {
  double m = 0.0;
  for (double v : c.data()) m = std::fmax(m, std::fabs(v));
  return m;
}

}  // namespace

TEST_CASE("projecting with a rotation equals rotating the projection, to rounding",
          "[envmap][project][rotation]") {
  const int w = 128, h = 64, lmax = 8;
  const std::vector<float> img = render_latlong(w, h, [](Vec3 d) {
    return Rgb{std::exp(3 * d.z) + (d.y > 0.9 ? 50.0 : 0.0), 1.0 + d.x * d.y, std::fabs(d.x)};
  });
  ProjectOptions plain;
  plain.lmax = lmax;
  const ShCoeffs base = project(img, w, h, plain);
  // Sums of 8192 texels with magnitudes up to max|L|: rounding ~1e-13 of the largest value.
  const double tol = 1e-13 * max_abs(base);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  for (int t = 0; t < 3; ++t) {
    ProjectOptions opt = plain;
    opt.rotation = matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
    if (t == 2) opt.axes = Axes::parse("x,z,-y");
    const ShCoeffs rotated = project(img, w, h, opt);
    const ShCoeffs expected = sh::rotate(base, opt.rotation * axes_matrix(opt.axes),
                                         {sh::RotationMethod::zxzxz, false});
    for (std::size_t i = 0; i < base.data().size(); ++i) {
      CHECK(std::fabs(rotated.data()[i] - expected.data()[i]) <= tol);
    }
  }
  // --axes alone, mirrors included.
  for (const char* spec : {"x,z,-y", "-x,y,z", "z,x,y"}) {
    ProjectOptions opt = plain;
    opt.axes = Axes::parse(spec);
    const ShCoeffs expected = sh::rotate(base, axes_matrix(opt.axes), {sh::RotationMethod::zxzxz, false});
    const ShCoeffs got = project(img, w, h, opt);
    for (std::size_t i = 0; i < base.data().size(); ++i) {
      CHECK(std::fabs(got.data()[i] - expected.data()[i]) <= tol);
    }
  }
  // The identity takes the default path: bitwise the same result.
  ProjectOptions id = plain;
  id.rotation = Mat3::identity();
  const ShCoeffs same = project(img, w, h, id);
  CHECK(std::memcmp(same.data().data(), base.data().data(), base.data().size_bytes()) == 0);
}

TEST_CASE("projecting the rotated map equals rotating the projection, within the quadrature error",
          "[envmap][project][rotation]") {
  const int lmax = 4, w = 256, h = 128;
  const sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g;
  std::vector<double> c(y.size());
  double l1 = 0.0;
  for (double& v : c) {
    v = u(rng);
    l1 += std::fabs(v);
  }
  auto f = [&](Vec3 d) {
    basis.eval(d, y);
    double s = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) s += c[i] * y[i];
    return s;
  };
  ProjectOptions opt;
  opt.lmax = lmax;
  const ShCoeffs pf = project(render_latlong(w, h, [&](Vec3 d) { return Rgb{f(d), 0, 0}; }), w, h, opt);
  const double bound = (1.0 + std::sqrt(2.0 * lmax + 1.0)) * l1 * quadrature_tolerance(lmax, h);
  for (int t = 0; t < 3; ++t) {
    Mat3 q = matrix_from_quaternion(g(rng), g(rng), g(rng), g(rng));
    if (t == 2) q = q * axes_matrix(Axes::parse("-x,y,z"));  // a mirror
    const ShCoeffs pg = project(render_latlong(w, h, [&](Vec3 d) { return Rgb{f(transpose(q) * d), 0, 0}; }), w, h, opt);
    const ShCoeffs expected = sh::rotate(pf, q, {sh::RotationMethod::zxzxz, false});
    double worst = 0.0;
    for (int i = 0; i < pf.size(); ++i) worst = std::fmax(worst, std::fabs(pg(i, 0) - expected(i, 0)));
    INFO("worst " << worst << " bound " << bound);
    CHECK(worst <= bound);
    // And it is not trivially satisfied: the rotation moved the coefficients by far more.
    double moved = 0.0;
    for (int i = 0; i < pf.size(); ++i) moved = std::fmax(moved, std::fabs(expected(i, 0) - pf(i, 0)));
    CHECK(moved > 10 * bound);
  }
}

}  // namespace t_unit_envmap_project_rotation_test
