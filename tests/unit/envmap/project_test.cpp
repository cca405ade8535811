// SPDX-License-Identifier: MIT
// Projection of lat-long maps (src/envmap/project.h) against analytic cases.
//
// Quadrature error used for tolerances. Each texel contributes L(centre) Y(centre) times its
// exact solid angle. The grid's own poles are +-Y (the lat-long image's top and bottom),
// theta and phi below are angles about that axis. In phi the W-point rule is exact for a
// band-limited product (its azimuthal degree <= 2 lmax < W about any axis). In theta, with
// h = pi/H and g(theta) the phi integral of the product, the Euler-Maclaurin expansion of
// this midpoint-type rule (each band's weight is h sin(theta_c)(1 - h^2/24 + ...)) gives
//   error = (h^2 / 24) (g(0) + g(pi) - integral) + O(h^4 lmax^4),
// with g(0) = 2 pi f(+Y), g(pi) = 2 pi f(-Y) for the product f. Since |g| <= (2 lmax + 1)/2
// by the addition theorem, for unit-normalised products
//   |error| <= (h^2 / 24)(2 lmax + 2) + O(h^4 lmax^4).
// quadrature_tolerance() is that bound with 25% for the O(h^4) remainder and the float
// rounding of the rendered map (~6e-8 relative).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/constants.h"
#include "envmap/latlong.h"
#include "envmap/project.h"
#include "sh/basis.h"
#include "support/maps.h"

namespace t_unit_envmap_project_test {

using shbake::Axes;
using shbake::Exec;
using shbake::Vec3;
using shbake::envmap::LatLongLayout;
using shbake::envmap::ProjectOptions;
using shbake::envmap::Projector;
using shbake::sh::ShCoeffs;
using shbake::test::render_latlong;
using shbake::test::Rgb;

namespace {

double leading_error_scale(int height) {
  const double h = shbake::kPi / height;
  return h * h / 24.0;
}

double quadrature_tolerance(int lmax, int height) {
  return 1.25 * leading_error_scale(height) * (2.0 * lmax + 2.0);
}

ShCoeffs project(const std::vector<float>& img, int w, int h, const ProjectOptions& opt,
                 int strip_rows = 0) {
  const LatLongLayout layout(w, h);
  Projector p(layout, opt);
  const int strip = strip_rows > 0 ? strip_rows : h;
  for (int y0 = 0; y0 < h; y0 += strip) {
    const int rows = std::min(strip, h - y0);
    const auto offset = static_cast<std::size_t>(y0) * static_cast<std::size_t>(w) * 3;
    p.add_rows({y0, rows,
               std::span<const float>(img.data() + offset, static_cast<std::size_t>(rows * w * 3))});
  }
  return p.result();
}

bool bitwise_equal(const ShCoeffs& a, const ShCoeffs& b) {
  return a.lmax() == b.lmax() && a.channels() == b.channels() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size_bytes()) == 0;
}

}  // namespace

TEST_CASE("projecting a constant map gives L00 = 2 sqrt(pi) c", "[envmap][project]") {
  // Y_00 is constant and the texel solid angles sum to 4 pi exactly, so L00 is exact to
  // double rounding over the sum: 1e-12 relative is the bar. The other
  // coefficients are the quadrature error of integrating Y_lm alone (g(0) + g(pi) terms).
  constexpr double kL00Tolerance = 1e-12;
  const double c = 0.75;
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1024, 512}, {333, 167}, {2, 1}}) {
    const std::vector<float> img = render_latlong(w, h, [&](Vec3) { return Rgb{c, 2 * c, 0}; });
    ProjectOptions opt;
    opt.lmax = 4;
    const ShCoeffs sh = project(img, w, h, opt);
    INFO(w << "x" << h);
    CHECK(std::fabs(sh(0, 0) - 2 * std::sqrt(shbake::kPi) * c) <= kL00Tolerance * sh(0, 0));
    CHECK(std::fabs(sh(0, 1) - 4 * std::sqrt(shbake::kPi) * c) <= kL00Tolerance * sh(0, 1));
    CHECK(sh(0, 2) == 0.0);
    for (int i = 1; i < sh.size(); ++i) {
      CHECK(std::fabs(sh(i, 0)) <= c * std::sqrt(shbake::kFourPi) * quadrature_tolerance(4, h));
    }
  }
}

TEST_CASE("an 8K constant map keeps L00 to 1e-9 (double accumulation)", "[envmap][project]") {
  // docs/numerics.md#accumulation: a float running sum is off by 14% here; double is ~1e-12.
  const int w = 8192, h = 4096;
  const LatLongLayout layout(w, h);
  ProjectOptions opt;
  opt.lmax = 0;
  Projector p(layout, opt);
  const std::vector<float> strip(static_cast<std::size_t>(w) * 64 * 3, 3.0f);
  for (int y0 = 0; y0 < h; y0 += 64) p.add_rows({y0, 64, strip});
  const ShCoeffs sh = p.result();
  CHECK(std::fabs(sh(0, 0) / (2 * std::sqrt(shbake::kPi) * 3.0) - 1.0) <= 1e-9);
  CHECK(p.texel_count() == std::int64_t{w} * h);
  CHECK(std::fabs(p.solid_angle_sum() - shbake::kFourPi) <= 1e-9);
}

TEST_CASE("a map holding Y_lm projects back to the unit vector", "[envmap][project][slow]") {
  for (auto [lmax, w, h] : std::vector<std::tuple<int, int, int>>{{2, 64, 32}, {4, 128, 64},
                                                                 {8, 256, 128}, {12, 257, 129}}) {
    const shbake::sh::Basis basis(lmax);
    std::vector<double> y(static_cast<std::size_t>(basis.size()));
    std::vector<double> y_up(y.size()), y_down(y.size());
    basis.eval({0, 1, 0}, y_up);
    basis.eval({0, -1, 0}, y_down);
    const double tol = quadrature_tolerance(lmax, h);
    const double e1 = leading_error_scale(h);
    double worst = 0, worst_vs_prediction = 0;
    for (int j = 0; j < basis.size(); ++j) {
      const std::vector<float> img = render_latlong(w, h, [&](Vec3 d) {
        basis.eval(d, y);
        return Rgb{y[static_cast<std::size_t>(j)], 0.0, 0.0};
      });
      ProjectOptions opt;
      opt.lmax = lmax;
      const ShCoeffs sh = project(img, w, h, opt);
      for (int i = 0; i < sh.size(); ++i) {
        const double err = sh(i, 0) - (i == j ? 1.0 : 0.0);
        worst = std::max(worst, std::fabs(err));
        // The leading Euler-Maclaurin term, from the product's values at the grid poles.
        const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
        const double g_poles = shbake::kTwoPi * (y_up[ui] * y_up[uj] + y_down[ui] * y_down[uj]);
        const double predicted = e1 * (g_poles - (i == j ? 1.0 : 0.0));
        worst_vs_prediction = std::max(worst_vs_prediction, std::fabs(err - predicted));
      }
    }
    INFO("lmax " << lmax << " at " << w << "x" << h << ": worst error " << worst
                 << ", tolerance " << tol << ", worst deviation from the leading term "
                 << worst_vs_prediction);
    CHECK(worst <= tol);
    // The error is the predicted h^2 term up to the O(h^4) remainder (a tenth of the bound).
    CHECK(worst_vs_prediction <= 0.1 * tol);
  }
}

TEST_CASE("a single lit texel projects to Y_lm at its centre times its solid angle",
          "[envmap][project]") {
  const int w = 64, h = 32, lmax = 10;
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (auto [x0, y0] : std::vector<std::pair<int, int>>{{0, 0}, {17, 9}, {63, 31}, {32, 16}}) {
    std::vector<float> img(static_cast<std::size_t>(w * h * 3), 0.0f);
    img[static_cast<std::size_t>((y0 * w + x0) * 3 + 1)] = 5.0f;
    ProjectOptions opt;
    opt.lmax = lmax;
    const ShCoeffs sh = project(img, w, h, opt);
    basis.eval(shbake::test::latlong_texel_dir(x0, y0, w, h), y);
    const double omega = shbake::envmap::latlong_texel_solid_angle(y0, w, h);
    for (int i = 0; i < sh.size(); ++i) {
      CHECK(std::fabs(sh(i, 1) - 5.0 * omega * y[static_cast<std::size_t>(i)]) <= 1e-14);
      CHECK(sh(i, 0) == 0.0);
    }
  }
}

TEST_CASE("projection is byte-identical for any thread count and strip size", "[envmap][project]") {
  const int w = 300, h = 150;
  const std::vector<float> img = render_latlong(w, h, [](Vec3 d) {
    return Rgb{1.0 + d.x * d.y, std::exp(3 * d.z), std::fabs(d.x) + 1e4 * (d.y > 0.99)};
  });
  for (int lmax : {2, 7, 40}) {
    ProjectOptions opt;
    opt.lmax = lmax;
    opt.exec = Exec{1};
    const ShCoeffs reference = project(img, w, h, opt);
    for (int threads : {2, 3, 8}) {
      for (int strip : {1, 7, 64, h}) {
        opt.exec = Exec{threads};
        INFO("lmax " << lmax << " threads " << threads << " strip " << strip);
        CHECK(bitwise_equal(project(img, w, h, opt, strip), reference));
      }
    }
  }
}

TEST_CASE("projection with --axes: a function written in the target frame projects to its own coefficients",
          "[envmap][project]") {
  // Projecting with axes A computes integral f(d) Y_i(A d) dd. For f(d) = Y_j(A d) that is
  // delta_ij by orthonormality (A is orthogonal), within the quadrature bound above.
  const int lmax = 3, w = 256, h = 128;
  const shbake::sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (const char* spec : {"x,z,-y", "-x,-y,z", "z,x,y", "-x,y,z", "y,x,z"}) {
    const Axes axes = Axes::parse(spec);
    for (int j = 0; j < basis.size(); ++j) {
      const std::vector<float> img = render_latlong(w, h, [&](Vec3 d) {
        basis.eval(axes.apply(d), y);
        return Rgb{y[static_cast<std::size_t>(j)], 0, 0};
      });
      ProjectOptions opt;
      opt.lmax = lmax;
      opt.axes = axes;
      const ShCoeffs sh = project(img, w, h, opt);
      for (int i = 0; i < sh.size(); ++i) {
        INFO("axes " << spec << " rendered Y_" << j << " coefficient " << i);
        CHECK(std::fabs(sh(i, 0) - (i == j ? 1.0 : 0.0)) <= quadrature_tolerance(lmax, h));
      }
    }
  }
  // An explicit case: with x,z,-y the output z' is -y, so a lobe around +Y (up) sits at
  // z' = -1 and shows up as a negative L_1,0 with no x' or y' component.
  const std::vector<float> up = render_latlong(w, h, [](Vec3 d) { return Rgb{std::max(0.0, d.y), 0, 0}; });
  ProjectOptions opt;
  opt.lmax = 1;
  opt.axes = Axes::parse("x,z,-y");
  const ShCoeffs sh = project(up, w, h, opt);
  CHECK(sh(2, 0) < -0.9 * std::fabs(sh(0, 0)));
  CHECK(std::fabs(sh(1, 0)) < 1e-3);
  CHECK(std::fabs(sh(3, 0)) < 1e-3);
}

TEST_CASE("projector refuses out-of-order strips and early results", "[envmap][project]") {
  const LatLongLayout layout(8, 4);
  Projector p(layout, ProjectOptions{});
  const std::vector<float> row(8 * 3, 1.0f);
  CHECK_THROWS(p.result());
  CHECK_THROWS(p.add_rows({1, 1, row}));
  p.add_rows({0, 1, row});
  CHECK_THROWS(p.add_rows({0, 1, row}));
  CHECK_FALSE(p.complete());
}

TEST_CASE("lane count depends on lmax only and bounds memory", "[envmap][project]") {
  CHECK(Projector::lane_count(0) == 64);
  CHECK(Projector::lane_count(2) == 64);
  CHECK(Projector::lane_count(1000) == 1);
  for (int lmax : {0, 10, 100, 300, 1000, 2800}) {
    const auto bytes = static_cast<double>(Projector::lane_count(lmax)) *
                       shbake::sh::num_coeffs(lmax) * 3 * 2 * sizeof(double);
    CHECK((bytes <= 64.0 * (1 << 20) || Projector::lane_count(lmax) == 1));
  }
}

}  // namespace t_unit_envmap_project_test
