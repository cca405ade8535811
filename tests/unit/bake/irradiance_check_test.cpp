// SPDX-License-Identifier: MIT
// bake/irradiance_check: the error estimate `shbake irradiance` records (and warns on)
// against the full brute force, on real maps with a strong sun and on synthetic ones.
//
// The full brute force is envmap::IrradianceReference at level 9 (1024 x 512 cells, bound
// ~1e-5 relative on these maps) on the map's luminance, at verify's 16384 Fibonacci
// normals: the figure `shbake verify` would report for the luminance. The estimate uses
// 256 normals and at most 512 texel blocks; measured on the 18 Poly Haven 1k maps it is
// within 0.2 to 10 % of the full figure, and never further than 4 % of it plus 0.002:
// that is the bar (kEstimate*).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

#include "bake/irradiance.h"
#include "bake/irradiance_check.h"
#include "envmap/irradiance_reference.h"
#include "bake/verify.h"
#include "envmap/latlong.h"
#include "sh/evaluate.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_unit_bake_irradiance_check_test {

namespace t = shbake::test;
using shbake::Vec3;
using shbake::bake::IrradianceBake;

namespace {

constexpr double kEstimateRelative = 0.04;
constexpr double kEstimateAbsolute = 0.002;

double luminance(const std::array<double, 3>& w, double r, double g, double b) { return w[0] * r + w[1] * g + w[2] * b; }

// The full figure: the written irradiance's luminance (SH and lights) against the level-9
// brute force of the map's luminance, mean over 16384 normals, floored as verify floors.
double full_mean_relative(const std::string& path, const IrradianceBake& bake) {
  const auto& w = shbake::bake::ErrorCheckOptions{}.luminance_weights;
  shbake::bake::MapInput in;
  in.path = path;
  std::optional<shbake::envmap::IrradianceReference> ref;
  std::vector<Vec3> dirs;
  std::vector<double> omega;
  std::vector<float> y3;
  shbake::bake::scan_map(in, [&](const shbake::envmap::Layout& l, int y0, int rows, std::span<const float> rgb) {
    const auto width = static_cast<std::size_t>(l.width());
    if (!ref) ref.emplace(shbake::envmap::IrradianceReference::level_for(std::int64_t{l.width()} * l.height(), 9));
    dirs.resize(width * static_cast<std::size_t>(rows));
    omega.resize(dirs.size());
    y3.resize(3 * dirs.size());
    for (int r = 0; r < rows; ++r) {
      const auto at = static_cast<std::size_t>(r) * width;
      l.row_geometry(y0 + r, std::span(dirs).subspan(at, width), std::span(omega).subspan(at, width));
    }
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const auto v = static_cast<float>(luminance(w, rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]));
      y3[3 * i] = y3[3 * i + 1] = y3[3 * i + 2] = v;
    }
    ref->add(dirs, omega, y3);
  });
  ref->finish();
  const auto normals = shbake::bake::fibonacci_sphere(16384);
  std::vector<shbake::envmap::IrradianceEstimate> e(normals.size());
  ref->evaluate(normals, e, shbake::Exec{2});
  const auto sh = shbake::sh::irradiance_from_radiance(bake.radiance);
  double peak = 0.0, bound = 0.0, sum = 0.0;
  for (const auto& x : e) peak = std::max(peak, x.value[0]);
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const auto v = shbake::sh::evaluate(sh, normals[k]);
    double got = luminance(w, v[0], v[1], v[2]);
    for (const auto& l : bake.document.lights) {
      got += luminance(w, l.irradiance[0], l.irradiance[1], l.irradiance[2]) * std::max(0.0, dot(normals[k], l.direction));
    }
    const double denom = std::max(e[k].value[0], shbake::bake::kRelativeFloor * peak);
    sum += std::fabs(got - e[k].value[0]) / denom;
    bound = std::max(bound, e[k].bound[0] / denom);
  }
  CHECK(bound < 1e-3);  // the reference itself is far sharper than the bar
  return sum / static_cast<double>(normals.size());
}

IrradianceBake bake_map(const std::string& path, bool sun) {
  shbake::bake::MapInput in;
  in.path = path;
  shbake::bake::IrradianceOptions o;
  o.exec.threads = 2;
  if (sun) o.sun = shbake::envmap::SunOptions{};
  return shbake::bake::irradiance_from_map(in, o);
}

}  // namespace

TEST_CASE("the error estimate of park.hdr and sunrise.hdr matches the full brute force and warns",
          "[bake][irradiance][check][hdri]") {
  for (const char* name : {"park.hdr", "sunrise.hdr"}) {
    const auto map = t::real_map(std::string("polyhaven-1k-hdr/") + name);
    if (!map) continue;
    const std::string path = map->string();
    INFO(name);
    const IrradianceBake plain = bake_map(path, false);
    REQUIRE(plain.document.error_estimate);
    const auto& e = *plain.document.error_estimate;
    const double full = full_mean_relative(path, plain);
    CHECK(std::fabs(e.mean_relative - full) <= kEstimateRelative * full + kEstimateAbsolute);
    CHECK(e.mean_relative > 0.2);  // 25 % and 55 %: lmax 2 misleads here
    CHECK(e.misleads);
    CHECK(*std::min_element(e.minimum.begin(), e.minimum.end()) < 0.0);  // and goes negative
    CHECK(e.blocks <= 512);
    // With the sun as a light the figure drops below the threshold (about ten times).
    const IrradianceBake sun = bake_map(path, true);
    REQUIRE(sun.document.lights.size() == 1);
    const auto& s = *sun.document.error_estimate;
    CHECK(std::fabs(s.mean_relative - full_mean_relative(path, sun)) <=
          kEstimateRelative * s.mean_relative + kEstimateAbsolute);
    CHECK(s.mean_relative < e.mean_relative / 5);
    CHECK_FALSE(s.misleads);
  }
}

TEST_CASE("a constant and a smooth low-degree map give a tiny estimate and no warning", "[bake][irradiance][check]") {
  t::TempDir dir;
  const std::string constant = dir.file("constant.exr"), smooth = dir.file("smooth.exr");
  t::write_image(constant, 256, 128, t::render_latlong(256, 128, [](Vec3) { return t::Rgb{0.7, 0.5, 0.3}; }));
  // Radiance of degree 2, positive: its lmax 2 irradiance is exact but for the quadrature.
  t::write_image(smooth, 256, 128, t::render_latlong(256, 128, [](Vec3 d) {
    return t::Rgb{1.0 + 0.3 * d.y + 0.2 * d.x * d.z, 0.8 + 0.25 * d.z - 0.1 * d.x * d.y, 0.6 + 0.2 * d.x * d.x};
  }));
  for (const std::string& map : {constant, smooth}) {
    INFO(map);
    const IrradianceBake b = bake_map(map, false);
    REQUIRE(b.document.error_estimate);
    const auto& e = *b.document.error_estimate;
    // What remains is the estimate's own error: the blocks straddling each normal's
    // horizon, 11 degrees wide here as on a 1k map (measured 2.7e-3 on the smooth map; the
    // kEstimateAbsolute term of the real-map bar is this error), an order of magnitude
    // below the threshold.
    CHECK(e.mean_relative < e.threshold / 10);
    CHECK_FALSE(e.misleads);
    CHECK(*std::min_element(e.minimum.begin(), e.minimum.end()) > 0.0);
  }
}

TEST_CASE("a synthetic sun makes lmax 2 mislead, the estimate is identical for any thread count",
          "[bake][irradiance][check]") {
  t::TempDir dir;
  const std::string map = dir.file("sun.exr");
  const Vec3 sun = shbake::normalize(Vec3{0.4, 0.7, -0.6});
  t::write_image(map, 512, 256, t::render_latlong(512, 256, [&](Vec3 d) {
    if (dot(d, sun) > std::cos(0.03)) return t::Rgb{4e4, 3.6e4, 3e4};
    return d.y > 0 ? t::Rgb{1.0, 1.1, 1.3} : t::Rgb{0.3, 0.25, 0.2};
  }));
  shbake::bake::MapInput in;
  in.path = map;
  shbake::bake::IrradianceOptions o;
  o.exec.threads = 1;
  const IrradianceBake one = shbake::bake::irradiance_from_map(in, o);
  o.exec.threads = 2;
  const IrradianceBake two = shbake::bake::irradiance_from_map(in, o);
  const auto& e = *one.document.error_estimate;
  CHECK(e.misleads);
  CHECK(e.mean_relative > e.threshold);
  CHECK(e.mean_relative == two.document.error_estimate->mean_relative);
  CHECK(e.max_relative == two.document.error_estimate->max_relative);
  // The error does not depend on the output frame, with or without the sun as a light:
  // only the rounding of the re-expressed coefficients and directions differs (1e-9).
  for (const bool sun_light : {false, true}) {
    o.sun.reset();
    if (sun_light) o.sun = shbake::envmap::SunOptions{};
    o.axes = shbake::Axes{};
    const auto base = *shbake::bake::irradiance_from_map(in, o).document.error_estimate;
    o.axes = shbake::Axes::parse("-z,x,-y");
    const auto turned = *shbake::bake::irradiance_from_map(in, o).document.error_estimate;
    INFO(sun_light);
    CHECK(turned.mean_relative == Approx(base.mean_relative).epsilon(1e-9));
    CHECK(turned.max_relative == Approx(base.max_relative).epsilon(1e-9));
  }
}

TEST_CASE("BlockSums is the texel sum for blocks wholly above the horizon, in either strip layout",
          "[bake][irradiance][check]") {
  const int w = 64, h = 32;
  // Light only on a cap around +y: for normals within 30 degrees of +y every lit block
  // lies above the horizon, so E_map is the texel sum (rounding only).
  const auto rgb = t::render_latlong(w, h, [](Vec3 d) {
    const double v = d.y > 0.9 ? 2.0 + d.x : 0.0;
    return t::Rgb{v, 0.5 * v, 0.25 * v};
  });
  const shbake::envmap::LatLongLayout layout(w, h);
  const std::array<double, 3> weights{0.2126, 0.7152, 0.0722};
  shbake::bake::BlockSums interleaved(layout, 32, weights), planar(layout, 32, weights);
  std::vector<float> planar_rgb(rgb.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        planar_rgb[static_cast<std::size_t>(3 * w * y + c * w + x)] = rgb[static_cast<std::size_t>(3 * (w * y + x) + c)];
      }
    }
  }
  interleaved.add_rows(layout, 0, h, rgb);
  planar.add_rows(layout, 0, h / 2, std::span(planar_rgb).subspan(0, planar_rgb.size() / 2), shbake::RgbLayout::planar_rows);
  planar.add_rows(layout, h / 2, h / 2, std::span(planar_rgb).subspan(planar_rgb.size() / 2),
                  shbake::RgbLayout::planar_rows);
  CHECK(interleaved.blocks() == 32);
  CHECK(interleaved.block_size() == 8);
  const t::LatLongTexels texels(rgb, w, h);
  for (const Vec3 n : {Vec3{0, 1, 0}, shbake::normalize(Vec3{0.3, 1, 0.2}), shbake::normalize(Vec3{-0.4, 1, 0.1})}) {
    const auto exact = texels.integrate(n, [](double x) { return x > 0 ? x : 0.0; });
    const double y = luminance(weights, static_cast<double>(exact[0]), static_cast<double>(exact[1]),
                               static_cast<double>(exact[2]));
    CHECK(interleaved.irradiance(n) == Approx(y).epsilon(1e-12));
    CHECK(planar.irradiance(n) == interleaved.irradiance(n));
  }
}

}  // namespace t_unit_bake_irradiance_check_test
