// SPDX-License-Identifier: MIT
// The lat-long layout against OpenEXR's own environment-map functions (ImfEnvmap) and
// against closed forms for its solid angles.
#include <catch2/catch.hpp>

#include <ImfEnvmap.h>

#include <cmath>
#include <vector>

#include "core/constants.h"
#include "envmap/latlong.h"

namespace t_unit_envmap_latlong_test {

using shbake::Vec3;
using namespace shbake::envmap;

namespace {

// ImfEnvmap works in float: sin/cos of angles up to pi carry ~1e-7 absolute error, and a
// float pixel position ~6e-8 relative. 2e-6 bounds both with a margin.
constexpr double kFloatOracle = 2e-6;

double distance(Vec3 a, Vec3 b) { return shbake::length(a - b); }

}  // namespace

TEST_CASE("lat-long directions agree with OpenEXR LatLongMap::direction", "[envmap][latlong]") {
  // OpenEXR maps pixel position p in [min, max] of the data window linearly onto
  // longitude +pi..-pi and latitude +pi/2..-pi/2. shbake's continuous (u, v) in [0, 1]
  // is that same mapping with p = u (W - 1), so both must give the same direction at every
  // (u, v): same axis at the centre, same up, same sense of increasing x.
  for (auto [w, h] : std::vector<std::pair<int, int>>{{64, 32}, {1000, 500}, {37, 19}, {8, 4}}) {
    const Imath::Box2i window({0, 0}, {w - 1, h - 1});
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; x += std::max(1, w / 16)) {
        const double u = (x + 0.5) / w, v = (y + 0.5) / h;
        const Imath::V2f pixel(static_cast<float>(u * (w - 1)), static_cast<float>(v * (h - 1)));
        const Imath::V3f e = Imf::LatLongMap::direction(window, pixel);
        const Vec3 ours = latlong_to_dir(u, v);
        INFO(w << "x" << h << " texel (" << x << ", " << y << ")");
        CHECK(distance(ours, {e.x, e.y, e.z}) <= kFloatOracle);
      }
    }
  }
}

TEST_CASE("lat-long landmarks: centre +Z, top +Y, right of centre towards -X", "[envmap][latlong]") {
  const Imath::Box2i window({0, 0}, {99, 49});
  auto exr = [&](double u, double v) {
    const Imath::V3f e = Imf::LatLongMap::direction(
        window, Imath::V2f(static_cast<float>(u * 99), static_cast<float>(v * 49)));
    return Vec3{e.x, e.y, e.z};
  };
  CHECK(distance(latlong_to_dir(0.5, 0.5), {0, 0, 1}) == 0.0);
  CHECK(distance(latlong_to_dir(0.5, 0.0), {0, 1, 0}) <= 1e-15);
  CHECK(distance(latlong_to_dir(0.25, 0.5), {1, 0, 0}) <= 1e-15);
  CHECK(distance(latlong_to_dir(0.75, 0.5), {-1, 0, 0}) <= 1e-15);
  CHECK(distance(latlong_to_dir(0.0, 0.5), {0, 0, -1}) <= 1e-15);
  for (auto [u, v] : std::vector<std::pair<double, double>>{{0.5, 0.5}, {0.5, 0.0}, {0.25, 0.5}, {0.75, 0.5}}) {
    CHECK(distance(latlong_to_dir(u, v), exr(u, v)) <= kFloatOracle);
  }
}

TEST_CASE("lat-long pixel positions agree with OpenEXR LatLongMap::pixelPosition", "[envmap][latlong]") {
  const int w = 512, h = 256;
  const Imath::Box2i window({0, 0}, {w - 1, h - 1});
  for (int i = 0; i < 500; ++i) {
    const double t = 0.37 + 2.1 * i, p = 0.11 + 1.3 * i;
    const Vec3 d{std::sin(t) * std::cos(p), std::cos(t), std::sin(t) * std::sin(p)};
    const Imath::V2f e = Imf::LatLongMap::pixelPosition(
        window, Imath::V3f(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z)));
    const LatLongUv uv = dir_to_latlong(d);
    // Away from the +-pi longitude seam, where the two may pick opposite edges.
    if (uv.u < 1e-3 || uv.u > 1 - 1e-3) continue;
    CHECK(std::fabs(uv.u * (w - 1) - e.x) <= 1e-3);
    CHECK(std::fabs(uv.v * (h - 1) - e.y) <= 1e-3);
  }
}

TEST_CASE("lat-long direction and position are inverse", "[envmap][latlong]") {
  for (int i = 1; i < 200; ++i) {
    const double u = std::fmod(0.618033988749895 * i, 1.0), v = (i + 0.5) / 200.0;
    const LatLongUv back = dir_to_latlong(latlong_to_dir(u, v));
    CHECK(std::fabs(back.u - u) <= 1e-12);
    CHECK(std::fabs(back.v - v) <= 1e-12);
  }
}

TEST_CASE("lat-long texel solid angles sum to 4 pi and match the band formula", "[envmap][latlong]") {
  // Closed form per row: (2 pi / W)(cos theta_y - cos theta_y+1), here evaluated as the
  // plain difference in long double (the library uses the cancellation-free product form).
  // The difference cancels near the poles: its own error is ~2 ulp(long double) = 1.1e-19
  // absolute over a band as small as 1 - cos(pi / H), so the bound is 1e-15 + 2e-19 / band.
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {3, 2}, {64, 32}, {1000, 500}, {4097, 2049}, {16384, 8192}}) {
    long double sum = 0;
    double worst = 0;
    for (int y = 0; y < h; ++y) {
      const long double pi = 3.141592653589793238462643383279502884L;
      const long double band = (2 * pi / w) * (std::cos(pi * y / h) - std::cos(pi * (y + 1) / h));
      const double got = latlong_texel_solid_angle(y, w, h);
      const long double cos_difference = band * w / (2 * pi);
      const long double allowed = 1e-15L + 2e-19L / cos_difference;
      worst = std::max(worst, static_cast<double>(std::fabs(got - band) / band / allowed));
      sum += static_cast<long double>(got) * w;
    }
    INFO(w << "x" << h);
    CHECK(worst <= 1.0);  // worst error as a fraction of its allowed bound
    CHECK(std::fabs(static_cast<double>(sum) - shbake::kFourPi) / shbake::kFourPi <= 1e-13);
  }
}

TEST_CASE("lat-long layout rows carry unit directions and the row solid angle", "[envmap][latlong]") {
  const LatLongLayout layout(32, 16);
  std::vector<Vec3> dirs(32);
  std::vector<double> omega(32);
  for (int y = 0; y < 16; ++y) {
    layout.row_geometry(y, dirs, omega);
    for (int x = 0; x < 32; ++x) {
      CHECK(std::fabs(shbake::length(dirs[static_cast<std::size_t>(x)]) - 1.0) <= 1e-15);
      CHECK(distance(dirs[static_cast<std::size_t>(x)], latlong_to_dir((x + 0.5) / 32, (y + 0.5) / 16)) <= 1e-15);
      CHECK(omega[static_cast<std::size_t>(x)] == latlong_texel_solid_angle(y, 32, 16));
    }
  }
  CHECK_THROWS(LatLongLayout(0, 4));
}

}  // namespace t_unit_envmap_latlong_test
