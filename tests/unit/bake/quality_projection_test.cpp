// SPDX-License-Identifier: MIT
// bake::QualityIntegrator, the integration stage of project_map at a quality setting:
// reference (and any setting without a grid) is make_integrator's integrator unchanged, byte
// for byte; with a grid, degrees <= 4 are the exact integrator's at lmax 4 and agree with the
// per-texel sum (a second algorithm) to rounding, and the degrees above are
// envmap::project_reduced of the envmap::Downsampler grid.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bake/projection_method.h"
#include "bake/quality_projection.h"
#include "core/axes.h"
#include "core/error.h"
#include "envmap/cube.h"
#include "envmap/downsample.h"
#include "envmap/latlong.h"
#include "envmap/project_reduced.h"
#include "envmap/quality.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"

using namespace shbake;
using bake::ProjectionMethod;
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
    integrator.add_rows(y0, rows, std::span<const float>(img).subspan(3 * w * static_cast<std::size_t>(y0),
                                                                      3 * w * static_cast<std::size_t>(rows)));
  }
  return integrator.result();
}

envmap::ReducedMap feed_grid(envmap::Downsampler& down, const envmap::Layout& layout,
                             const std::vector<float>& img) {
  const auto w = static_cast<std::size_t>(layout.width());
  for (int y0 = 0; y0 < layout.height(); y0 += kStrip) {
    const int rows = std::min(kStrip, layout.height() - y0);
    down.add_rows(y0, rows, std::span<const float>(img).subspan(3 * w * static_cast<std::size_t>(y0),
                                                                3 * w * static_cast<std::size_t>(rows)));
  }
  return down.finish();
}

bool same_bytes(const ShCoeffs& a, const ShCoeffs& b) {
  return a.lmax() == b.lmax() && a.data().size() == b.data().size() &&
         std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("a quality without a grid is make_integrator's integrator, byte for byte", "[bake][quality]") {
  const envmap::LatLongLayout latlong(256, 128);
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 64, envmap::CubeConvention::openexr);
  for (const envmap::Layout* layout : {static_cast<const envmap::Layout*>(&latlong),
                                       static_cast<const envmap::Layout*>(&cube)}) {
    const std::vector<float> img = test_image(layout->width(), layout->height());
    for (const int lmax : {2, 8}) {
      for (const Quality q : {Quality::reference, Quality::automatic, Quality::draft}) {
        INFO(layout->name() << " lmax " << lmax << " " << envmap::quality_name(q));
        envmap::ProjectOptions options;
        options.lmax = lmax;
        envmap::QualityOptions quality;
        quality.quality = q;
        // draft on a 256 x 128 map: 64 rows, 4 texels per cell, fewer than kMinReduction;
        // the 64 x 384 cube likewise (3 texels a cell); auto is reference or balanced.
        REQUIRE(envmap::reduced_rows(*layout, lmax, quality) == 0);
        bake::QualityIntegrator integrator(ProjectionMethod::automatic, *layout, options, quality, "map");
        const ProjectionMethod method =
            bake::resolve_projection_method(ProjectionMethod::automatic, *layout, options, "map");
        const auto plain = bake::make_integrator(method, *layout, options);
        CHECK(same_bytes(feed(integrator, *layout, img), feed(*plain, *layout, img)));
        CHECK(integrator.method() == method);
        CHECK(!integrator.reduced());
        io::ProjectionRecord record;
        integrator.record(record);
        CHECK(record.method == bake::projection_method_name(method));
        CHECK(record.grid == "source");
        CHECK(record.grid_width == layout->width());
        CHECK(record.grid_height == layout->height());
        CHECK(record.exact_lmax == lmax);
        CHECK(record.max_resolution == 0);
        CHECK(record.quality == envmap::quality_name(envmap::resolve_quality(q, *layout)));
      }
    }
  }
}

TEST_CASE("with a grid, degrees <= 4 are exact and the rest come from the reduced grid", "[bake][quality]") {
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
    bake::QualityIntegrator integrator(ProjectionMethod::automatic, *layout, options, quality, "map");
    REQUIRE(integrator.reduced());
    const ShCoeffs got = feed(integrator, *layout, img);
    REQUIRE(got.lmax() == 8);

    // Degrees <= 4: the integrator auto picks at lmax 4 (the row kernel on a lat-long map).
    envmap::ProjectOptions low = options;
    low.lmax = envmap::kExactLmax;
    const ProjectionMethod low_method =
        bake::resolve_projection_method(ProjectionMethod::automatic, *layout, low, "map");
    CHECK(integrator.method() == low_method);
    CHECK(low_method == (layout == &latlong ? ProjectionMethod::row_kernel : ProjectionMethod::per_texel));
    const ShCoeffs exact = feed(*bake::make_integrator(low_method, *layout, low), *layout, img);
    const ShCoeffs per_texel = feed(*bake::make_integrator(ProjectionMethod::per_texel, *layout, low), *layout, img);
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
    io::ProjectionRecord record;
    integrator.record(record);
    CHECK(record.quality == (layout == &latlong ? "reference" : "balanced"));  // auto, resolved
    CHECK(record.grid == "latlong");
    CHECK(record.grid_width == 32);
    CHECK(record.grid_height == 16);
    CHECK(record.exact_lmax == 4);
    CHECK(record.max_resolution == 16);
    CHECK(integrator.texel_count() == std::int64_t{layout->width()} * layout->height());
  }
}

TEST_CASE("the quality integrator keeps resolve_projection_method's refusals", "[bake][quality]") {
  const envmap::CubeLayout cube(envmap::CubeArrangement::strip_v, 64, envmap::CubeConvention::openexr);
  const envmap::LatLongLayout latlong(1024, 512);
  envmap::ProjectOptions options;
  options.lmax = 8;
  envmap::QualityOptions draft;
  draft.quality = Quality::draft;
  REQUIRE(envmap::reduced_rows(latlong, 8, draft) > 0);
  // A method for lat-long maps on a cube, and the row kernel above its lmax, even though
  // with the grid only degrees <= 4 would use it.
  CHECK_THROWS_AS(bake::QualityIntegrator(ProjectionMethod::separable, cube, options, draft, "map"), Error);
  CHECK_THROWS_AS(bake::QualityIntegrator(ProjectionMethod::row_kernel, latlong, options, draft, "map"), Error);
  options.lmax = sh::kMaxLmax + 1;
  CHECK_THROWS_AS(bake::QualityIntegrator(ProjectionMethod::per_texel, latlong, options, draft, "map"), Error);
}
