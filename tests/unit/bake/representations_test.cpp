// SPDX-License-Identifier: MIT
// bake::measure_representations on a synthetic sky with a sun: every candidate's measured
// error against an independent brute-force irradiance (the long-double texel loop of
// tests/support/sphere.h at the same normals), the "+sun" candidates, determinism, and the
// choice by budget.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bake/representations.h"
#include "core/error.h"
#include "sh/sphere_samples.h"
#include "support/maps.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_unit_bake_representations_test {

namespace t = shbake::test;
using shbake::Vec3;

namespace {

constexpr int kW = 256, kH = 128;

// Sky 1 + 0.3 x above, ground 0.25 below, a sun of 1.5 degrees radius at 2e4.
std::vector<float> sky_with_sun() {
  const Vec3 sun = shbake::normalize(Vec3{0.3, 0.5, 0.8});
  const double cos_radius = std::cos(1.5 * 3.14159265358979 / 180);
  return t::render_latlong(kW, kH, [&](Vec3 d) {
    if (shbake::dot(d, sun) >= cos_radius) return t::Rgb{2e4, 1.8e4, 1.5e4};
    const double v = d.z > 0 ? 1.0 + 0.3 * d.x : 0.25;
    return t::Rgb{v, 0.9 * v, 0.8 * v};
  });
}

shbake::io::RepresentationsReport measure(const std::string& map, int threads) {
  shbake::bake::MapInput in;
  in.path = map;
  shbake::bake::RepresentationsOptions o;
  o.sample_rows = 32;
  o.exec.threads = threads;
  return shbake::bake::measure_representations(in, shbake::sh::default_representations(3, true), o);
}

}  // namespace

TEST_CASE("measured representation errors agree with an independent brute-force irradiance", "[bake][representation]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  const std::vector<float> rgb = sky_with_sun();
  t::write_image(map, kW, kH, rgb);
  const auto report = measure(map, 2);
  REQUIRE(report.lights.size() == 1);
  REQUIRE(report.normals == 32u * 64u);
  CHECK(report.reference_bound < 1e-3);

  // The texel sum of L max(0, n . d) dOmega at the same normals, in long double.
  const auto samples = shbake::sh::sphere_samples(32);
  const t::LatLongTexels texels(rgb, kW, kH);
  bool has_l2 = false, has_l2_sun = false;
  double l2_error = 0, l2_sun_error = 0;
  for (const auto& row : report.rows) {
    INFO(row.name);
    const double worst = t::max_relative_irradiance_error(texels, samples.dirs, [&](Vec3 n) {
      std::array<double, 3> e{};
      shbake::sh::evaluate(row.representation, n, e);
      return e;
    }, 1e-3);
    // The reference differs from the texel sum by at most bound x denominator, which moves
    // a relative error by at most bound (1 + error) (and the peak, hence the floor, by as much).
    CHECK(std::fabs(row.error.worst() - worst) <= 2 * report.reference_bound * (1 + worst) + 1e-9);
    if (row.name == "l2") { has_l2 = true; l2_error = worst; }
    if (row.name == "l2+sun") { has_l2_sun = true; l2_sun_error = worst; }
    if (row.name.find("+nonneg") != std::string::npos && row.name.find("window") == std::string::npos) {
      for (double m : row.error.minimum) CHECK(m >= 0.0);
    }
  }
  REQUIRE(has_l2);
  REQUIRE(has_l2_sun);
  // Extracting the sun removes the ringing a compact source causes (docs/numerics.md).
  CHECK(l2_sun_error < 0.5 * l2_error);

  // Identical for any thread count.
  const auto again = measure(map, 3);
  REQUIRE(again.rows.size() == report.rows.size());
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    INFO(report.rows[i].name);
    CHECK(again.rows[i].error.max_relative == report.rows[i].error.max_relative);
    CHECK(again.rows[i].error.rms_relative == report.rows[i].error.rms_relative);
  }

  // Budgets, for each metric: the cheapest meeting one, or Error(limit) naming the best.
  for (const auto metric : {shbake::sh::ErrorMetric::max_over_peak, shbake::sh::ErrorMetric::max_relative,
                            shbake::sh::ErrorMetric::rms_relative}) {
    INFO(shbake::sh::error_metric_name(metric));
    for (const auto& target : report.rows) {
      const double budget = target.error.worst(metric) * (1 + 1e-12);
      const std::size_t pick = shbake::bake::require_budget(report, budget, metric);
      const auto& chosen = report.rows[pick];
      INFO(target.name << " -> " << chosen.name);
      CHECK(chosen.error.worst(metric) <= budget);
      for (const auto& other : report.rows) {
        if (other.error.worst(metric) <= budget) CHECK(chosen.representation.floats() <= other.representation.floats());
      }
    }
    try {
      shbake::bake::require_budget(report, 1e-9, metric);
      FAIL("no error");
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::limit);
      const auto best = std::min_element(report.rows.begin(), report.rows.end(), [&](const auto& a, const auto& b) {
        return a.error.worst(metric) < b.error.worst(metric);
      });
      CHECK(std::string(e.what()).find("by " + best->name) != std::string::npos);
    }
  }
  // With no metric named, a budget bounds max_over_peak: the tightest max_over_peak of the
  // candidates is met, while no candidate's max_relative (divided by less) is that small.
  double tightest = 1e300;
  for (const auto& row : report.rows) tightest = std::min(tightest, row.error.worst(shbake::sh::ErrorMetric::max_over_peak));
  CHECK_THROWS_AS(shbake::bake::require_budget(report, tightest, shbake::sh::ErrorMetric::max_relative), shbake::Error);
  CHECK_NOTHROW(shbake::bake::require_budget(report, tightest));
  CHECK_THROWS_AS(shbake::bake::require_budget(report, -1.0), shbake::Error);
}

}  // namespace t_unit_bake_representations_test
