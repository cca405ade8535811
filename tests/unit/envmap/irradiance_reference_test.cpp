// SPDX-License-Identifier: MIT
// envmap::IrradianceReference against the direct texel loop of tests/support/sphere.h
// (LatLongTexels::integrate with the clamped cosine, long double, its own directions and
// solid angles): the two compute the same texel sum, so they must agree to within the
// bound the reference reports, on any map and at any cell level; and the bound must be
// small at the default level.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "envmap/irradiance_reference.h"
#include "core/constants.h"
#include "envmap/latlong.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/sphere.h"

namespace t_unit_envmap_irradiance_reference_test {

namespace t = shbake::test;
using shbake::Vec3;
using shbake::envmap::IrradianceReference;

namespace {

double clamped_cosine(double x) { return x > 0 ? x : 0; }

IrradianceReference build(const std::vector<float>& rgb, int w, int h, int level) {
  IrradianceReference ref(level);
  const shbake::envmap::LatLongLayout layout(w, h);
  std::vector<Vec3> dirs(static_cast<std::size_t>(w));
  std::vector<double> omega(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    layout.row_geometry(y, dirs, omega);
    const auto row = std::span(rgb).subspan(static_cast<std::size_t>(3 * w * y), static_cast<std::size_t>(3 * w));
    ref.add(dirs, omega, row, shbake::Exec{2});
  }
  ref.finish();
  return ref;
}

struct Agreement {
  double worst_excess = -1;  // max of |E - texel sum| - bound, over normals and channels
  double max_bound_rel = 0;  // max of bound / E
  double max_err_rel = 0;    // max of |E - texel sum| / E
};

// Rounding of the double sums against the long-double reference: the sums run over up to
// 5e5 texels of one sign, 1e-13 of the map's flux covers it (the project tests see 1e-12
// of L00 over the same count in a longer chain of operations).
constexpr double kRounding = 1e-13;

Agreement compare(const IrradianceReference& ref, const t::LatLongTexels& texels, const std::vector<Vec3>& normals) {
  Agreement a;
  const auto flux = texels.integrate({0, 0, 1}, [](double) { return 1.0; });
  for (const Vec3 n : normals) {
    const auto exact = texels.integrate(n, clamped_cosine);
    const auto got = ref.evaluate(n);
    for (std::size_t c = 0; c < 3; ++c) {
      const double e = static_cast<double>(exact[c]);
      const double err = std::fabs(got.value[c] - e);
      a.worst_excess = std::max(a.worst_excess, err - got.bound[c] - kRounding * static_cast<double>(flux[c]));
      a.max_bound_rel = std::max(a.max_bound_rel, got.bound[c] / e);
      a.max_err_rel = std::max(a.max_err_rel, err / e);
    }
  }
  return a;
}

}  // namespace

TEST_CASE("brute-force irradiance reference matches the texel loop within its bound", "[bake][verify]") {
  const std::string sample = t::source_dir() + "/data/sample/studio.exr";
  int w = 0, h = 0;
  const std::vector<float> rgb = t::read_image_rgb(sample, w, h);
  const t::LatLongTexels texels(rgb, w, h);
  const auto normals = t::fibonacci_dirs(48);
  // The bound is rigorous at every level, however coarse. At the default level 8 (512 x 256
  // cells, four texels a cell for this 1024 x 512 map) it is below 2e-4 of E (measured
  // 1.3e-4, from the cells of the studio's small bright lights that cross a horizon); the
  // actual error is smaller still (measured 2.4e-5).
  for (int level : {0, 3, 8}) {
    const IrradianceReference ref = build(rgb, w, h, level);
    CHECK(ref.texel_count() == static_cast<std::int64_t>(w) * h);
    const Agreement a = compare(ref, texels, normals);
    INFO("level " << level << ": max bound / E " << a.max_bound_rel << ", max error / E " << a.max_err_rel);
    CHECK(a.worst_excess <= 0);
    if (level == 8) {
      CHECK(a.max_bound_rel < 2e-4);
      CHECK(a.max_err_rel <= a.max_bound_rel);
    }
  }
}

TEST_CASE("brute-force irradiance reference is rigorous for a sun and exact for fine cells", "[bake][verify]") {
  // A sky of 1 with one texel at 1e5 (a sun 1e5 times the sky, docs/numerics.md#compact-sources):
  // the bound must hold where the sun's cell straddles the horizon of n. Normals are also
  // placed on that horizon on purpose.
  const int w = 128, h = 64;
  std::vector<float> rgb = t::render_latlong(w, h, [](Vec3 d) {
    const double v = d.y > 0 ? 1.0 : 0.2;
    return t::Rgb{v, 0.5 * v, 0.25 * v};
  });
  const std::size_t sun = (static_cast<std::size_t>(20) * w + 40) * 3;
  for (std::size_t c = 0; c < 3; ++c) rgb[sun + c] = 1e5f;
  const Vec3 s = t::latlong_texel_dir(40, 20, w, h);
  std::vector<Vec3> normals = t::fibonacci_dirs(64);
  for (int k = 0; k < 16; ++k) {
    // Unit vectors perpendicular to the sun direction (n . s = 0), and just off it.
    const Vec3 a = shbake::normalize(shbake::cross(s, {0, 1, 0}));
    const Vec3 b = shbake::cross(s, a);
    const double phi = shbake::kTwoPi * k / 16;
    const Vec3 n = std::cos(phi) * a + std::sin(phi) * b;
    normals.push_back(n);
    normals.push_back(shbake::normalize(n + 1e-3 * s));
  }
  const t::LatLongTexels texels(rgb, w, h);
  for (int level : {2, 5, IrradianceReference::level_for(std::int64_t{w} * h, 10)}) {
    const IrradianceReference ref = build(rgb, w, h, level);
    const Agreement a = compare(ref, texels, normals);
    INFO("level " << level << ": max bound / E " << a.max_bound_rel << ", max error / E " << a.max_err_rel);
    CHECK(a.worst_excess <= 0);
  }
  // level_for gives leaves at least as many as texels: 2^(2k+1) >= w h.
  CHECK(IrradianceReference::level_for(std::int64_t{w} * h, 10) == 6);
  CHECK(IrradianceReference::level_for(std::int64_t{w} * h + 1, 10) == 7);
  CHECK(IrradianceReference::level_for(1, 10) == 0);
  CHECK(IrradianceReference::level_for(std::int64_t{1} << 40, 8) == 8);
}

TEST_CASE("brute-force irradiance reference of a constant map is pi c", "[bake][verify]") {
  // E = pi c for every normal; the texel sum differs from it by the quadrature error of the
  // clamped cosine, O(h^2) with h = pi / H (tests/unit/bake/irradiance_bruteforce_test.cpp).
  const int w = 256, h = 128;
  const double kQuad = (shbake::kPi / h) * (shbake::kPi / h);
  const std::vector<float> rgb = t::render_latlong(w, h, [](Vec3) { return t::Rgb{2.0, 1.0, 0.5}; });
  const IrradianceReference ref = build(rgb, w, h, 8);
  for (const Vec3 n : t::fibonacci_dirs(32)) {
    const auto e = ref.evaluate(n);
    CHECK(e.value[0] == Approx(shbake::kPi * 2.0).epsilon(kQuad));
    CHECK(e.value[2] == Approx(shbake::kPi * 0.5).epsilon(kQuad));
  }
}

}  // namespace t_unit_envmap_irradiance_reference_test
