// SPDX-License-Identifier: MIT
// Sun extraction (envmap/sun.h through bake::irradiance_from_map): on synthetic skies with a
// 1e5 sun the residual SH plus the analytic light must beat plain lmax 2 SH by at least 10x
// in maximum relative irradiance error over the sphere (docs/numerics.md#compact-sources), the
// light must be where and as bright as the sun that was drawn, and the detection criteria
// must reject what is not compact and bright.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bake/irradiance.h"
#include "core/constants.h"
#include "sh/evaluate.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_unit_bake_sun_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

constexpr double kPi = shbake::kPi;
constexpr double kSunRadius = 0.2665 * kPi / 180;  // the real sun's angular radius
constexpr double kSky = 1.0, kGround = 0.3;

struct Scene {
  Vec3 sun;
  double sun_radiance;
  double sun_radius = kSunRadius;
};

t::Rgb radiance(const Scene& s, Vec3 d) {
  if (shbake::dot(d, s.sun) >= std::cos(s.sun_radius)) return {s.sun_radiance, s.sun_radiance, s.sun_radiance};
  const double v = d.y > 0 ? kSky : kGround;
  return {v, v, v};
}

Vec3 from_elevation(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kPi / 180, a = azimuth_deg * kPi / 180;
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

struct Baked {
  shbake::bake::IrradianceBake plain;
  shbake::bake::IrradianceBake extracted;
};

Baked bake_both(const std::string& path, int lmax = 2, shbake::envmap::SunOptions sun = {}) {
  shbake::bake::MapInput in;
  in.path = path;
  shbake::bake::IrradianceOptions opt;
  opt.lmax = lmax;
  Baked b{shbake::bake::irradiance_from_map(in, opt), {}};
  opt.sun = sun;
  b.extracted = shbake::bake::irradiance_from_map(in, opt);
  return b;
}

// E of the residual SH plus every analytic light, treated as distant: irradiance at normal
// incidence times max(0, n . direction).
double with_lights(const shbake::bake::IrradianceBake& b, Vec3 n, int c) {
  double e = shbake::sh::evaluate(b.document.coeffs, n)[static_cast<std::size_t>(c)];
  for (const auto& l : b.document.lights) {
    e += l.irradiance[static_cast<std::size_t>(c)] * std::max(0.0, shbake::dot(n, l.direction));
  }
  return e;
}

}  // namespace

TEST_CASE("a 1e5 sun: residual SH + analytic light is >= 10x better than plain lmax 2 SH",
          "[bake][sun]") {
  t::TempDir dir;
  const int w = 2048, h = 1024;
  for (const Vec3 sun : {from_elevation(30, 40), from_elevation(5, 179.9)}) {
    const Scene scene{sun, 1e5};
    const std::vector<float> rgb = t::render_latlong(w, h, [&](Vec3 d) { return radiance(scene, d); });
    const std::string path = dir.file("sky.exr");
    t::write_image(path, w, h, rgb);
    const Baked b = bake_both(path);
    REQUIRE(b.extracted.document.lights.size() == 1);
    const auto& light = b.extracted.document.lights[0];

    // Truth: the sky/ground step has E = pi (kSky + kGround)/2 + pi (kSky - kGround)/2 n_y
    // exactly (rows align with the horizon); the sun texels replace sky texels, so they add
    // (L_sun - kSky) dOmega max(0, n . d) each, summed over the drawn texels.
    std::vector<Vec3> sun_dirs;
    std::vector<double> sun_omega;
    // Only rows within the disc's latitude band (plus a texel) can hold sun texels.
    const double sun_v = (0.5 - std::asin(sun.y) / kPi) * h;
    const int row0 = std::max(0, static_cast<int>(sun_v - kSunRadius / kPi * h) - 2);
    const int row1 = std::min(h, static_cast<int>(sun_v + kSunRadius / kPi * h) + 3);
    for (int y = row0; y < row1; ++y) {
      const double band = (2 * kPi / w) * (std::cos(kPi * y / h) - std::cos(kPi * (y + 1) / h));
      for (int x = 0; x < w; ++x) {
        const Vec3 d = t::latlong_texel_dir(x, y, w, h);
        if (shbake::dot(d, sun) >= std::cos(kSunRadius)) {
          sun_dirs.push_back(d);
          sun_omega.push_back(band);
        }
      }
    }
    REQUIRE(light.texels == static_cast<std::int64_t>(sun_dirs.size()));
    double drawn_omega = 0;
    for (double o : sun_omega) drawn_omega += o;
    CHECK(light.solid_angle == Approx(drawn_omega).epsilon(1e-12));
    CHECK(light.radiance[1] == Approx(1e5).epsilon(1e-7));  // float texels of 1e5
    // The centroid of the drawn disc lies within a texel of the sun's centre.
    CHECK(std::acos(std::min(1.0, shbake::dot(light.direction, sun))) < kPi / h);

    double plain_max = 0, extracted_max = 0;
    for (const Vec3 n : t::fibonacci_dirs(2000)) {
      double truth = kPi * (kSky + kGround) / 2 + kPi * (kSky - kGround) / 2 * n.y;
      for (std::size_t i = 0; i < sun_dirs.size(); ++i) {
        truth += (1e5 - kSky) * sun_omega[i] * std::max(0.0, shbake::dot(n, sun_dirs[i]));
      }
      const double plain = shbake::sh::evaluate(b.plain.document.coeffs, n)[1];
      plain_max = std::max(plain_max, std::fabs(plain - truth) / truth);
      extracted_max = std::max(extracted_max, std::fabs(with_lights(b.extracted, n, 1) - truth) / truth);
    }
    INFO("sun at (" << sun.x << ", " << sun.y << ", " << sun.z << "): max relative error plain " << plain_max
                    << ", residual + light " << extracted_max);
    CHECK(extracted_max * 10 <= plain_max);
    // docs/numerics.md#compact-sources measured 56 % for plain lmax 2 at this ratio; the residual is a
    // sky-like map (< 1 %).
    CHECK(plain_max > 0.1);
    CHECK(extracted_max < 0.01);
  }
}

TEST_CASE("sun extraction keeps what is not compact and bright in the SH", "[bake][sun]") {
  t::TempDir dir;
  const int w = 1024, h = 512;
  const std::string path = dir.file("sky.exr");
  auto lights_of = [&](const Scene& scene, shbake::envmap::SunOptions opt = {}) {
    t::write_image(path, w, h, t::render_latlong(w, h, [&](Vec3 d) { return radiance(scene, d); }));
    const Baked b = bake_both(path, 2, opt);
    return b;
  };
  SECTION("a dim sun (10 x the sky) is below the threshold") {
    const Baked b = lights_of({from_elevation(40, 0), 10.0, 1.0 * kPi / 180});
    CHECK(b.extracted.document.lights.empty());
    CHECK(b.extracted.document.sun_extraction->candidate_texels == 0);
    CHECK(b.extracted.document.coeffs == b.plain.document.coeffs);
  }
  SECTION("a large bright area (0.5 % of the sphere) is not compact") {
    const double r = std::acos(1 - 2 * 0.005);  // cap of 0.5 % of the sphere
    const Baked b = lights_of({from_elevation(40, 0), 1e4, r});
    CHECK(b.extracted.document.lights.empty());
    CHECK(b.extracted.document.sun_extraction->components == 1);
    // With a looser solid-angle limit it becomes a light.
    shbake::envmap::SunOptions loose;
    loose.max_solid_angle_fraction = 0.01;
    CHECK(lights_of({from_elevation(40, 0), 1e4, r}, loose).extracted.document.lights.size() == 1);
  }
  SECTION("a source across the lat-long seam and one at the pole are single lights") {
    for (const Vec3 sun : {Vec3{0, 0, -1}, Vec3{0, 1, 0}, Vec3{0, -1, 0}}) {
      const Baked b = lights_of({sun, 1e5, 1.0 * kPi / 180});
      REQUIRE(b.extracted.document.lights.size() == 1);
      CHECK(b.extracted.document.sun_extraction->components == 1);
      CHECK(shbake::dot(b.extracted.document.lights[0].direction, sun) > std::cos(kPi / h));
      CHECK(b.extracted.document.lights[0].flux_fraction > 0.5);
    }
  }
  SECTION("two separate suns are two lights, brightest first") {
    const Vec3 a = from_elevation(30, 10), c = from_elevation(50, 120);
    t::write_image(path, w, h, t::render_latlong(w, h, [&](Vec3 d) {
      if (shbake::dot(d, a) >= std::cos(0.01)) return t::Rgb{1e5, 1e5, 1e5};
      if (shbake::dot(d, c) >= std::cos(0.01)) return t::Rgb{5e4, 5e4, 5e4};
      return t::Rgb{1, 1, 1};
    }));
    const Baked b = bake_both(path);
    REQUIRE(b.extracted.document.lights.size() == 2);
    CHECK(shbake::dot(b.extracted.document.lights[0].direction, a) > 0.9999);
    CHECK(shbake::dot(b.extracted.document.lights[1].direction, c) > 0.9999);
  }
}

TEST_CASE("sun extraction on a real sun-lit map beats plain SH against brute force",
          "[bake][sun][hdri]") {
  const auto sunrise = t::real_map("polyhaven-1k-hdr/sunrise.hdr");  // bundled
  REQUIRE(sunrise);
  const std::string path = sunrise->string();
  int w = 0, h = 0;
  const std::vector<float> rgb = t::read_image_rgb(path, w, h);
  const t::LatLongTexels texels(rgb, w, h);
  const Baked b = bake_both(path);
  REQUIRE(b.extracted.document.lights.size() == 1);
  CHECK(b.extracted.document.lights[0].flux_fraction > 0.5);
  double plain_max = 0, extracted_max = 0;
  for (const Vec3 n : t::fibonacci_dirs(60)) {
    const double truth = static_cast<double>(texels.integrate(n, [](double x) { return x > 0 ? x : 0.0; })[1]);
    plain_max = std::max(plain_max, std::fabs(shbake::sh::evaluate(b.plain.document.coeffs, n)[1] - truth) / truth);
    extracted_max = std::max(extracted_max, std::fabs(with_lights(b.extracted, n, 1) - truth) / truth);
  }
  INFO("sunrise.hdr max relative error: plain " << plain_max << ", residual + light " << extracted_max);
  CHECK(extracted_max * 10 <= plain_max);
}

}  // namespace t_unit_bake_sun_test
