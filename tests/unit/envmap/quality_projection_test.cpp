// SPDX-License-Identifier: MIT
// envmap::QualityIntegrator, the integration stage of project_map at a quality setting:
// reference (and any setting without a grid) is make_integrator's integrator unchanged, byte
// for byte; with a grid, degrees <= 4 are the exact integrator's at lmax 4 and agree with the
// per-texel sum (a second algorithm) to rounding, and the degrees above are
// envmap::project_reduced of the envmap::Downsampler grid.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <random>

#include "core/axes.h"
#include "core/error.h"
#include "envmap/cube.h"
#include "envmap/downsample.h"
#include "envmap/latlong.h"
#include "envmap/probe.h"
#include "envmap/project_reduced.h"
#include "envmap/quality.h"
#include "envmap/quality_projection.h"
#include "sh/basis.h"
#include "sh/coeffs.h"

namespace t_unit_envmap_quality_projection_test {

using namespace shbake;
using envmap::ProjectionMethod;
using envmap::Quality;
using sh::ShCoeffs;

namespace {

// Degrees <= 4 by the row kernel against the per-texel sum: two double sums of the same
// 32 768 terms in different orders, ~1e-15 of the largest coefficient
// (tests/unit/envmap/latlong_rows_test.cpp derives the bound); 1e-13 leaves room and still
// fails for any grid (errors ~1e-4 and more).
constexpr double kRounding = 1e-13;

constexpr int kStrip = 16;

// Texel-wise values (not a function of direction): positive, uneven, a bright patch.
std::vector<float> test_image(int w, int h) {
  std::vector<float> img(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < img.size(); ++i) {
    img[i] = 0.5f + static_cast<float>((i * 7919) % 997) / 500.0f + ((i / 3) % 4099 == 7 ? 500.0f : 0.0f);
  }
  return img;
}

template <class Integrator>
ShCoeffs feed(Integrator& integrator, const envmap::Layout& layout, const std::vector<float>& img) {
  const auto w = static_cast<std::size_t>(layout.width());
  for (int y0 = 0; y0 < layout.height(); y0 += kStrip) {
    const int rows = std::min(kStrip, layout.height() - y0);
    integrator.add_rows({y0, rows, std::span<const float>(img).subspan(3 * w * static_cast<std::size_t>(y0),
                                                                      3 * w * static_cast<std::size_t>(rows))});
  }
  return integrator.result();
}

envmap::ReducedMap feed_grid(envmap::Downsampler& down, const envmap::Layout& layout,
                             const std::vector<float>& img) {
  const auto w = static_cast<std::size_t>(layout.width());
  for (int y0 = 0; y0 < layout.height(); y0 += kStrip) {
    const int rows = std::min(kStrip, layout.height() - y0);
    down.add_rows({y0, rows, std::span<const float>(img).subspan(3 * w * static_cast<std::size_t>(y0),
                                                                3 * w * static_cast<std::size_t>(rows))});
  }
  return down.finish();
}

bool same_bytes(const ShCoeffs& a, const ShCoeffs& b) {
  return a.lmax() == b.lmax() && a.data().size() == b.data().size() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("a quality without a grid is make_integrator's integrator, byte for byte", "[envmap][quality]") {
  const envmap::LatLongLayout latlong(256, 128);
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 64, envmap::CubeConvention::openexr);
  for (const envmap::Layout* layout : {static_cast<const envmap::Layout*>(&latlong),
                                       static_cast<const envmap::Layout*>(&cube)}) {
    const std::vector<float> img = test_image(layout->width(), layout->height());
    for (const int lmax : {2, 8}) {
      for (const Quality q : {Quality::reference, Quality::automatic}) {
        INFO(layout->name() << " lmax " << lmax << " " << envmap::quality_name(q));
        envmap::ProjectOptions options;
        options.lmax = lmax;
        envmap::QualityOptions quality;
        quality.quality = q;
        // No max_resolution: no grid, whatever the setting.
        REQUIRE(envmap::reduced_rows(*layout, lmax, quality) == 0);
        envmap::QualityIntegrator integrator(ProjectionMethod::automatic, *layout, options, quality, "map");
        const ProjectionMethod method =
            envmap::resolve_projection_method(ProjectionMethod::automatic, *layout, options, "map");
        const auto plain = envmap::make_integrator(method, *layout, options);
        CHECK(same_bytes(feed(integrator, *layout, img), feed(*plain, *layout, img)));
        CHECK(integrator.method() == method);
        CHECK(!integrator.reduced());
        const envmap::ProjectionSummary plan = integrator.summary();
        CHECK(plan.method == method);
        CHECK_FALSE(plan.reduced);
        CHECK(plan.grid_width == layout->width());
        CHECK(plan.grid_height == layout->height());
        CHECK(plan.exact_lmax == lmax);
        CHECK(plan.max_resolution == 0);
        CHECK(plan.quality == envmap::Quality::reference);  // auto, as it resolved
      }
    }
  }
}

TEST_CASE("auto resolves to reference on every layout and lmax, the same bake byte for byte", "[envmap][quality]") {
  // envmap/quality.h, kDefaultQuality: auto is the fastest setting never slower than
  // reference; no reduced grid is 1.5 times as fast at every lmax on any layout
  // (docs/performance.md#tradeoff), so it is reference on every layout. Never slower than
  // reference then means: the very same integrator, so the same bytes and no grid.
  const envmap::LatLongLayout latlong(256, 128);
  const envmap::CubeLayout strip(envmap::CubeArrangement::strip_v, 32, envmap::CubeConvention::openexr);
  const envmap::CubeLayout cross(envmap::CubeArrangement::cross_h, 32, envmap::CubeConvention::openexr);
  const envmap::ProbeLayout ball(envmap::ProbeKind::mirrorball, 96);
  const envmap::ProbeLayout angular(envmap::ProbeKind::angular, 96);
  for (const envmap::Layout* layout : std::initializer_list<const envmap::Layout*>{&latlong, &strip, &cross, &ball,
                                                                                   &angular}) {
    const std::vector<float> img = test_image(layout->width(), layout->height());
    for (const int lmax : {0, 2, 4, 5, 8, 16, 32, 64, 200}) {
      INFO(layout->name() << " lmax " << lmax);
      CHECK(envmap::resolve_quality(Quality::automatic, *layout, lmax) == Quality::reference);
      CHECK(envmap::resolve_quality(Quality::reference, *layout, lmax) == Quality::reference);
      if (lmax > 16) continue;  // the bytes: a few degrees suffice
      envmap::ProjectOptions options;
      options.lmax = lmax;
      envmap::QualityOptions automatic, reference;
      automatic.quality = Quality::automatic;
      reference.quality = Quality::reference;
      envmap::QualityIntegrator a(ProjectionMethod::automatic, *layout, options, automatic, "map");
      envmap::QualityIntegrator r(ProjectionMethod::automatic, *layout, options, reference, "map");
      CHECK(!a.reduced());
      CHECK(a.method() == r.method());
      CHECK(same_bytes(feed(a, *layout, img), feed(r, *layout, img)));
    }
  }
  CHECK(envmap::quality_name(Quality::automatic) == "auto");
  CHECK(envmap::quality_name(Quality::reference) == "reference");
}

TEST_CASE("with a grid, degrees <= 4 are exact and the rest come from the reduced grid", "[envmap][quality]") {
  const envmap::LatLongLayout latlong(256, 128);
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 64, envmap::CubeConvention::openexr);
  for (const envmap::Layout* layout : {static_cast<const envmap::Layout*>(&latlong),
                                       static_cast<const envmap::Layout*>(&cube)}) {
    INFO(layout->name());
    const std::vector<float> img = test_image(layout->width(), layout->height());
    envmap::ProjectOptions options;
    options.lmax = 8;
    options.axes = Axes::parse("z,x,y");
    envmap::QualityOptions quality;
    quality.quality = Quality::automatic;
    quality.max_resolution = 16;  // 32 x 16 cells: 64 or 48 texels each
    REQUIRE(envmap::reduced_rows(*layout, options.lmax, quality) == 16);
    envmap::QualityIntegrator integrator(ProjectionMethod::automatic, *layout, options, quality, "map");
    REQUIRE(integrator.reduced());
    const ShCoeffs got = feed(integrator, *layout, img);
    REQUIRE(got.lmax() == 8);

    // Degrees <= 4: the integrator auto picks at lmax 4 (the row kernel on a lat-long map).
    envmap::ProjectOptions low = options;
    low.lmax = envmap::kExactLmax;
    const ProjectionMethod low_method =
        envmap::resolve_projection_method(ProjectionMethod::automatic, *layout, low, "map");
    CHECK(integrator.method() == low_method);
    CHECK(low_method == (layout == &latlong ? ProjectionMethod::row_kernel : ProjectionMethod::per_texel));
    const ShCoeffs exact = feed(*envmap::make_integrator(low_method, *layout, low), *layout, img);
    const ShCoeffs per_texel = feed(*envmap::make_integrator(ProjectionMethod::per_texel, *layout, low), *layout, img);
    // Degrees above 4: the grid, projected on its own.
    envmap::Downsampler down(*layout, 16);
    const ShCoeffs reduced = envmap::project_reduced(feed_grid(down, *layout, img), options);
    double scale = 0.0;
    for (const double v : per_texel.data()) scale = std::max(scale, std::fabs(v));
    for (int i = 0; i < got.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        if (i < exact.size()) {
          CHECK(got(i, c) == exact(i, c));
          CHECK(std::fabs(got(i, c) - per_texel(i, c)) <= kRounding * scale);
        } else {
          CHECK(got(i, c) == reduced(i, c));
        }
      }
    }
    const envmap::ProjectionSummary plan = integrator.summary();
    CHECK(plan.quality == envmap::Quality::reference);  // auto, resolved
    CHECK(plan.reduced);
    CHECK(plan.grid_width == 32);
    CHECK(plan.grid_height == 16);
    CHECK(plan.exact_lmax == 4);
    CHECK(plan.max_resolution == 16);
    CHECK(integrator.texel_count() == std::int64_t{layout->width()} * layout->height());
  }
}

TEST_CASE("the quality integrator keeps resolve_projection_method's refusals", "[envmap][quality]") {
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 64, envmap::CubeConvention::openexr);
  const envmap::LatLongLayout latlong(1024, 512);
  envmap::ProjectOptions options;
  options.lmax = 8;
  envmap::QualityOptions draft;
  draft.max_resolution = 64;
  REQUIRE(envmap::reduced_rows(latlong, 8, draft) > 0);
  // A method for lat-long maps on a cube, and the row kernel above its lmax, even though
  // with the grid only degrees <= 4 would use it.
  CHECK_THROWS_AS(envmap::QualityIntegrator(ProjectionMethod::separable, cube, options, draft, "map"), Error);
  CHECK_THROWS_AS(envmap::QualityIntegrator(ProjectionMethod::row_kernel, latlong, options, draft, "map"), Error);
  options.lmax = sh::kMaxLmax + 1;
  CHECK_THROWS_AS(envmap::QualityIntegrator(ProjectionMethod::per_texel, latlong, options, draft, "map"), Error);
}

namespace {

/// Top-band relative error sqrt(sum (g - c)^2 / sum c^2) over degree l, all channels.
double band_error(const ShCoeffs& g, const ShCoeffs& c, int l) {
  double num = 0.0, den = 0.0;
  for (int i = l * l; i < (l + 1) * (l + 1); ++i) {
    for (int ch = 0; ch < c.channels(); ++ch) {
      num += (g(i, ch) - c(i, ch)) * (g(i, ch) - c(i, ch));
      den += c(i, ch) * c(i, ch);
    }
  }
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("a grid cap below lmax + 1 is refused, as such grids cannot carry the degree", "[envmap][quality]") {
  // envmap/quality.h "Minimum height". The refusal, at the boundary:
  const envmap::LatLongLayout layout(512, 256);
  envmap::ProjectOptions options;
  options.lmax = 16;
  envmap::QualityOptions quality;
  quality.quality = Quality::reference;
  quality.max_resolution = 16;
  try {
    envmap::QualityIntegrator(ProjectionMethod::automatic, layout, options, quality, "sky.exr");
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::invalid_argument);
    CHECK(std::string(e.what()) == "sky.exr: max_resolution 16 is too coarse for lmax 16: a lat-long grid of H rows "
                                   "carries degrees up to H - 1 only, so lmax 16 needs at least 17 rows (or no cap)");
  }
  quality.max_resolution = 17;
  CHECK(envmap::QualityIntegrator(ProjectionMethod::automatic, layout, options, quality, "sky.exr").reduced());
  quality.max_resolution = 1;
  options.lmax = envmap::kExactLmax;  // no grid at all: any cap is harmless
  CHECK_NOTHROW(envmap::QualityIntegrator(ProjectionMethod::automatic, layout, options, quality, "sky.exr"));
  CHECK_NOTHROW(envmap::check_grid_cap({Quality::reference, 0}, 100));  // no cap

  // Why: a band-limited map (random coefficients of equal energy per degree over a mean
  // 20 times larger, as real skies are mean-dominated) rendered at 512 x 256, its degree 16
  // from the grid. At H = lmax + 1 the grid's error is that of its cell size (measured
  // 0.11; bound 0.25); at H = lmax / 2 the 2H cells of each ring fold the mean into
  // m = 2H = lmax, and degree 16 is lost (measured 7.1; bound: above 100 %). The map's own
  // texel quadrature is ~(pi / 256)^2 of that, negligible.
  const int lmax = 16;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  ShCoeffs truth(lmax, 3);
  for (int l = 0; l <= lmax; ++l) {
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) {
      for (int ch = 0; ch < 3; ++ch) truth(i, ch) = g(rng) / std::sqrt(2.0 * l + 1);
    }
  }
  for (int ch = 0; ch < 3; ++ch) truth(0, ch) = 20.0;
  std::vector<float> img(static_cast<std::size_t>(layout.width()) * static_cast<std::size_t>(layout.height()) * 3);
  const sh::Basis basis(lmax);
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  for (int r = 0; r < layout.height(); ++r) {
    for (int x = 0; x < layout.width(); ++x) {
      basis.eval(envmap::latlong_to_dir((x + 0.5) / layout.width(), (r + 0.5) / layout.height()), y);
      for (int ch = 0; ch < 3; ++ch) {
        double v = 0.0;
        for (int i = 0; i < truth.size(); ++i) v += truth(i, ch) * y[static_cast<std::size_t>(i)];
        img[(static_cast<std::size_t>(r) * static_cast<std::size_t>(layout.width()) + static_cast<std::size_t>(x)) * 3 +
            static_cast<std::size_t>(ch)] = static_cast<float>(v);
      }
    }
  }
  envmap::ProjectOptions full;
  full.lmax = lmax;
  const auto grid_error = [&](int rows) {
    envmap::Downsampler down(layout, rows);
    return band_error(envmap::project_reduced(feed_grid(down, layout, img), full), truth, lmax);
  };
  const double at_minimum = grid_error(envmap::min_grid_rows(lmax)), at_half = grid_error(lmax / 2);
  INFO("degree-16 error: " << at_minimum << " at 17 rows, " << at_half << " at 8");
  CHECK(at_minimum < 0.25);
  CHECK(at_half > 1.0);
}

}  // namespace t_unit_envmap_quality_projection_test
