// SPDX-License-Identifier: MIT
// The separable integrator (lat-long transform in the grid frame, then D(M) into the
// requested frame) against the per-texel integrator (the basis at every texel direction
// of the requested frame): the same quadrature by two algorithms, so they agree to
// rounding whatever the map holds. Relative difference, as everywhere in this issue:
// max |a - b| over every index and channel divided by max |b|.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

#include "envmap/projection_method.h"
#include "core/axes.h"
#include "core/error.h"
#include "core/rotation.h"
#include "envmap/cube.h"
#include "envmap/latlong.h"
#include "sh/rotation.h"
#include "support/maps.h"

namespace t_unit_envmap_projection_method_test {

using namespace shbake;
using envmap::ProjectionMethod;
using sh::ShCoeffs;

namespace {

// Rounding of two double sums over the same texels plus one zxzxz rotation (<= 2e-15 of
// the band norm): measured 5e-16 to 4e-15 of the largest coefficient in these cases (and
// 2e-15 at lmax 64 on 512 x 256). The requirement is 1e-10; this checks 1e-13.
constexpr double kAgreement = 1e-13;

// Smooth terms, a sharp lobe (high degrees) and a step (all degrees), all channels
// different.
std::vector<float> test_map(int w, int h) {
  return test::render_latlong(w, h, [](Vec3 d) {
    const double spot = std::exp(60.0 * (d.x * 0.36 + d.y * 0.48 + d.z * 0.8 - 1.0));
    return test::Rgb{1.0 + 0.5 * d.x + d.y * d.z, 0.1 + 300.0 * spot,
                     std::fabs(d.z) + (d.x > 0.3 ? 2.0 : 0.0)};
  });
}

ShCoeffs integrate(ProjectionMethod method, const envmap::Layout& layout,
                   const envmap::ProjectOptions& options, const std::vector<float>& img, int strip) {
  const auto integrator = envmap::make_integrator(method, layout, options);
  const int w = layout.width(), h = layout.height();
  for (int y0 = 0; y0 < h; y0 += strip) {
    const int rows = std::min(strip, h - y0);
    integrator->add_rows({y0, rows, std::span<const float>(img).subspan(
                                       std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(y0),
                                       std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(rows))});
  }
  return integrator->result();
}

double relative_difference(const ShCoeffs& a, const ShCoeffs& b) {
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < a.data().size(); ++i) {
    worst = std::max(worst, std::fabs(a.data()[i] - b.data()[i]));
    scale = std::max(scale, std::fabs(b.data()[i]));
  }
  return worst / scale;
}

envmap::ProjectOptions frame(int lmax, const std::string& axes, const Mat3& rotation = Mat3::identity()) {
  envmap::ProjectOptions o;
  o.lmax = lmax;
  o.axes = Axes::parse(axes);
  o.rotation = rotation;
  o.exec = Exec{2};
  return o;
}

}  // namespace

TEST_CASE("separable and per-texel integrators agree in every kind of frame", "[envmap][separable]") {
  const Mat3 general = parse_rotation("zyz-deg:40,65,-20").matrix;
  const Mat3 turn_y = parse_rotation("axis-angle-deg:0,1,0,30").matrix;  // about the grid's pole
  // Even and odd sizes, m beyond the width (9 x 5 at lmax 20), and the tiny 1 x 1 and 2 x 1.
  for (auto [w, h, lmax] : std::vector<std::tuple<int, int, int>>{
           {64, 32, 6}, {257, 129, 12}, {101, 50, 24}, {201, 101, 40}, {9, 5, 20}, {1, 1, 3}, {2, 1, 4}}) {
    const envmap::LatLongLayout layout(w, h);
    const std::vector<float> img = test_map(w, h);
    for (const auto& [axes, rotation] : std::vector<std::pair<std::string, Mat3>>{
             {"x,y,z", Mat3::identity()},  // default: a general rotation of the grid
             {"z,x,y", Mat3::identity()},  // the grid frame: identity
             {"x,-z,y", Mat3::identity()},  // Z-up: keeps the polar axis, exact permutation
             {"-x,y,z", Mat3::identity()},  // a mirror
             {"x,y,z", general},
             {"x,z,-y", turn_y}}) {
      const envmap::ProjectOptions o = frame(lmax, axes, rotation);
      const ShCoeffs reference = integrate(ProjectionMethod::per_texel, layout, o, img, 16);
      const ShCoeffs fast = integrate(ProjectionMethod::separable, layout, o, img, 7);
      INFO(w << "x" << h << " lmax " << lmax << " axes " << axes);
      CHECK(relative_difference(fast, reference) <= kAgreement);
    }
  }
}

TEST_CASE("separable integrator above the rotation table's limit in every kind of frame", "[envmap][separable]") {
  // lmax 520 > sh::kMaxRotationLmax on a tiny map (the sums exercise m > W, where the
  // Fourier sums wrap around): a polar frame (exact permutation), the default frame (a
  // quarter turn generated band by band) and a general rotation (sh/rotation_banded.h).
  const int w = 6, h = 3, lmax = sh::kMaxRotationLmax + 8;
  const envmap::LatLongLayout layout(w, h);
  const std::vector<float> img = test_map(w, h);
  for (const auto& [axes, rotation] : std::vector<std::pair<std::string, Mat3>>{
           {"x,-z,y", Mat3::identity()},
           {"x,y,z", Mat3::identity()},
           {"x,y,z", parse_rotation("zyz-deg:40,65,-20").matrix}}) {
    const envmap::ProjectOptions o = frame(lmax, axes, rotation);
    REQUIRE(envmap::resolve_projection_method(ProjectionMethod::automatic, layout, o, "m") ==
            ProjectionMethod::separable);
    const ShCoeffs reference = integrate(ProjectionMethod::per_texel, layout, o, img, 3);
    const ShCoeffs fast = integrate(ProjectionMethod::separable, layout, o, img, 2);
    // The two evaluate the basis by different routes (per direction, or at azimuth 0 times
    // exact Fourier factors, then a rotation), whose rounding grows about linearly with l
    // (sh/basis.h): measured 1e-13 to 2e-13 here, against ~2e-15 at lmax 64.
    constexpr double kHighDegreeAgreement = 1e-12;
    INFO("axes " << axes);
    CHECK(relative_difference(fast, reference) <= kHighDegreeAgreement);
  }
}

TEST_CASE("separable integrator equals per-texel at lmax 64 and 1000 to 1e-12 of L00", "[envmap][separable]") {
  // The FFT path (real FFTs per row, ring pairs, vectorised Legendre sums, then the
  // rotation into the frame) against the basis at every texel: the same quadrature, so
  // the difference is rounding. Sizes: 130 x 65 resolves lmax 64 (W >= 2 lmax + 1,
  // H >= lmax + 1); no map that resolves lmax 1000 is small enough for a per-texel
  // reference here (2001 x 1001 texels times 10^6 basis values), so lmax 1000 runs on
  // 8 x 9 and 7 x 9, where every degree aliases onto a few rings and columns and all
  // coefficients are of the order of L00 (the hardest case for rounding: nothing decays).
  // 9 rows reach within 10 degrees of the poles, so the sectoral seeds underflow and the
  // scaled recurrence is exercised; W = 7 takes the generic odd radix. Measured: 2e-15 of
  // L00 at lmax 64; 1e-13 to 2e-13 at lmax 1000, which is the per-texel basis's own
  // rounding there (5e-13 of a row's maximum at l = 1000, docs/numerics.md).
  constexpr double kOfL00 = 1e-12;
  for (auto [w, h, lmax, axes] : std::vector<std::tuple<int, int, int, std::string>>{
           {130, 65, 64, "z,x,y"}, {130, 65, 64, "x,y,z"}, {8, 9, 1000, "z,x,y"}, {8, 9, 1000, "x,y,z"},
           {7, 9, 1000, "z,x,y"}}) {
    const envmap::LatLongLayout layout(w, h);
    const std::vector<float> img = test_map(w, h);
    const envmap::ProjectOptions o = frame(lmax, axes);
    const ShCoeffs reference = integrate(ProjectionMethod::per_texel, layout, o, img, h);
    const ShCoeffs fast = integrate(ProjectionMethod::separable, layout, o, img, 4);
    double worst = 0.0, l00 = 0.0;
    for (int c = 0; c < 3; ++c) l00 = std::max(l00, std::fabs(reference(0, c)));
    for (std::size_t i = 0; i < fast.data().size(); ++i) {
      worst = std::max(worst, std::fabs(fast.data()[i] - reference.data()[i]));
    }
    INFO(w << "x" << h << " lmax " << lmax << " axes " << axes << ": " << worst / l00 << " of L00");
    CHECK(worst <= kOfL00 * l00);
  }
}

TEST_CASE("separable integrator is byte-identical for any thread count and strip size",
          "[envmap][separable]") {
  const int w = 131, h = 65;
  const envmap::LatLongLayout layout(w, h);
  const std::vector<float> img = test_map(w, h);
  envmap::ProjectOptions o = frame(16, "x,y,z", parse_rotation("quat:0.9,0.1,0.3,0.2").matrix);
  o.exec = Exec{1};
  const ShCoeffs reference = integrate(ProjectionMethod::separable, layout, o, img, h);
  for (int threads : {2, 3}) {
    for (int strip : {1, 8, 64}) {
      o.exec = Exec{threads};
      const ShCoeffs c = integrate(ProjectionMethod::separable, layout, o, img, strip);
      CHECK(std::memcmp(c.data().data(), reference.data().data(), c.data().size_bytes()) == 0);
    }
  }
}

TEST_CASE("separable integrator reports every texel and 4 pi", "[envmap][separable]") {
  const envmap::LatLongLayout layout(99, 40);
  const auto integrator = envmap::make_integrator(ProjectionMethod::separable, layout, frame(8, "x,y,z"));
  const std::vector<float> img(std::size_t{3} * 99 * 40, 1.0f);
  integrator->add_rows({0, 40, img});
  CHECK(integrator->texel_count() == 99 * 40);
  // Rows summed in order: rounding of 40 additions.
  CHECK(std::fabs(integrator->solid_angle_sum() - 4 * M_PI) <= 1e-13);
  CHECK(integrator->method() == ProjectionMethod::separable);
  CHECK(integrator->rotation_method() == "zxzxz");
  CHECK_THROWS_AS(envmap::make_integrator(ProjectionMethod::separable, layout, frame(8, "x,-z,y"))->result(),
                  Error);  // no rows added yet
}

TEST_CASE("projection method choice", "[envmap][separable]") {
  const envmap::LatLongLayout latlong(64, 32);
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 8, envmap::CubeConvention::openexr);
  using envmap::resolve_projection_method;
  const auto resolve = [](ProjectionMethod m, const envmap::Layout& l, const envmap::ProjectOptions& o) {
    return resolve_projection_method(m, l, o, "sky.exr");
  };
  // auto on lat-long: the row kernel up to its lmax (any frame), separable above.
  const int cross = envmap::kSeparableMinLmax;
  REQUIRE(cross == envmap::kMaxRowKernelLmax + 1);
  for (int l = 0; l < cross; ++l) {
    CHECK(resolve(ProjectionMethod::automatic, latlong, frame(l, "x,y,z")) == ProjectionMethod::row_kernel);
    CHECK(resolve(ProjectionMethod::automatic, latlong, frame(l, "-x,z,y")) == ProjectionMethod::row_kernel);
  }
  CHECK(resolve(ProjectionMethod::automatic, latlong, frame(cross, "x,y,z")) == ProjectionMethod::separable);
  CHECK(resolve(ProjectionMethod::automatic, cube, frame(2, "x,y,z")) == ProjectionMethod::per_texel);
  CHECK(resolve(ProjectionMethod::row_kernel, latlong, frame(4, "x,y,z")) == ProjectionMethod::row_kernel);
  CHECK_THROWS_MATCHES(resolve(ProjectionMethod::row_kernel, latlong, frame(5, "x,y,z")), Error,
                       Catch::Predicate<Error>([](const Error& e) { return e.kind() == ErrorKind::invalid_argument; }));
  CHECK_THROWS_MATCHES(resolve(ProjectionMethod::row_kernel, cube, frame(2, "x,y,z")), Error,
                       Catch::Predicate<Error>([](const Error& e) { return e.kind() == ErrorKind::invalid_argument; }));
  CHECK(resolve(ProjectionMethod::automatic, cube, frame(64, "x,y,z")) == ProjectionMethod::per_texel);
  CHECK(resolve(ProjectionMethod::per_texel, latlong, frame(64, "x,y,z")) == ProjectionMethod::per_texel);
  CHECK(resolve(ProjectionMethod::separable, latlong, frame(1, "x,y,z")) == ProjectionMethod::separable);
  // Every lmax and every frame: no fallback to per-texel above the X90 table's limit.
  for (int high : {sh::kMaxRotationLmax + 1, 2000, sh::kMaxLmax}) {
    for (const char* axes : {"x,y,z", "z,x,y", "-x,z,y"}) {
      CHECK(resolve(ProjectionMethod::automatic, latlong, frame(high, axes)) == ProjectionMethod::separable);
      CHECK(resolve(ProjectionMethod::separable, latlong, frame(high, axes)) == ProjectionMethod::separable);
    }
  }
  CHECK_THROWS_MATCHES(resolve(ProjectionMethod::separable, cube, frame(8, "x,y,z")), Error,
                       Catch::Predicate<Error>([](const Error& e) {
                         return e.kind() == ErrorKind::invalid_argument &&
                                std::string(e.what()).find("sky.exr") != std::string::npos &&
                                std::string(e.what()).find("strip-v") != std::string::npos;
                       }));
}

}  // namespace t_unit_envmap_projection_method_test
