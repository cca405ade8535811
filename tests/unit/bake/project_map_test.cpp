// SPDX-License-Identifier: MIT
// project_map's strip layout (core/rgb_layout.h): without an observer the strips are
// decoded in the layout the integrator reads fastest (planar rows for the row kernel),
// with one they are interleaved. The independent expectation is the interleaved run: the
// coefficients, the texel report and the colour record must be the same bytes, through
// the texel policies, a matrix and an OCIO colour conversion, on odd and even widths and
// with and without the reader thread.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "bake/project_map.h"
#include "envmap/quality_projection.h"
#include "envmap/latlong.h"
#include "support/maps.h"
#include "support/temp_dir.h"

namespace t_unit_bake_project_map_test {

namespace t = shbake::test;
using shbake::RgbLayout;
using shbake::bake::MapInput;
using shbake::envmap::ProjectionMethod;
using shbake::envmap::QualityIntegrator;

namespace {

// A map with per-texel structure, negative values, two NaN and an infinity.
std::vector<float> test_map(int w, int h) {
  std::vector<float> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    rgb[i] = static_cast<float>(std::sin(0.013 * static_cast<double>(i)) * 2.0 + 1.5 +
                                0.25 * static_cast<double>(i % 7));
  }
  rgb[3 * static_cast<std::size_t>(w) * 5 + 7] = std::numeric_limits<float>::quiet_NaN();
  rgb[3 * static_cast<std::size_t>(w) * 5 + 2] = std::numeric_limits<float>::infinity();
  rgb[rgb.size() - 4] = std::numeric_limits<float>::quiet_NaN();
  return rgb;
}

bool same_bytes(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

}  // namespace

TEST_CASE("project_map gives the same bytes from planar and from interleaved strips",
          "[bake][project_map]") {
  t::TempDir dir;
  for (auto [w, h] : std::vector<std::pair<int, int>>{{130, 65}, {127, 200}}) {
    const std::string path = dir.file("map" + std::to_string(w) + ".exr");
    t::write_image(path, w, h, test_map(w, h));
    for (const char* space : {"lin_rec709", "ACEScg", "Gamma2.2"}) {
      for (int threads : {1, 2}) {
        MapInput in;
        in.path = path;
        in.layout = shbake::bake::LayoutChoice::latlong;  // 127x200 is no 2:1 shape
        in.texels.nonfinite = shbake::envmap::NonFinitePolicy::zero;
        in.color.input_space = space;
        shbake::envmap::ProjectOptions opt;
        opt.lmax = 2;
        opt.exec = shbake::Exec{threads};
        const shbake::bake::ProjectedMap planar = shbake::bake::project_map(in, opt);
        std::size_t strips = 0;
        const shbake::bake::ProjectedMap interleaved = shbake::bake::project_map(
            in, opt, {}, [&](const shbake::envmap::Layout&, int, int, std::span<const float>) { ++strips; });
        INFO(w << "x" << h << ", " << space << ", " << threads << " threads");
        CHECK(strips > 1);
        CHECK(same_bytes(planar.document.coeffs.data(), interleaved.document.coeffs.data()));
        CHECK(planar.texels.nan == 2);
        CHECK(planar.texels.inf == 1);
        CHECK(planar.texels.nan == interleaved.texels.nan);
        CHECK(planar.texels.inf == interleaved.texels.inf);
        CHECK(planar.texels.negative == interleaved.texels.negative);
        CHECK(planar.texels.negative > 0);
        CHECK(planar.texels.first_nonfinite.x == interleaved.texels.first_nonfinite.x);
        CHECK(planar.texels.first_nonfinite.y == interleaved.texels.first_nonfinite.y);
        CHECK(planar.texels.first_negative.x == interleaved.texels.first_negative.x);
        CHECK(planar.texels.first_negative.y == interleaved.texels.first_negative.y);
        CHECK(planar.document.color_space.conversion == interleaved.document.color_space.conversion);
      }
    }
  }
}

TEST_CASE("the integrators ask for planar strips exactly where the row kernel reads them",
          "[bake][project_map]") {
  const shbake::envmap::LatLongLayout latlong(64, 32);
  shbake::envmap::ProjectOptions opt;
  shbake::envmap::QualityOptions reference;
  for (int lmax : {0, 2, 4, 5, 8}) {
    opt.lmax = lmax;
    INFO("lmax " << lmax);
    const QualityIntegrator automatic(ProjectionMethod::automatic, latlong, opt, reference, "m");
    CHECK((automatic.strip_layout() == RgbLayout::planar_rows) == (lmax <= 4));
    const QualityIntegrator per_texel(ProjectionMethod::per_texel, latlong, opt, reference, "m");
    CHECK(per_texel.strip_layout() == RgbLayout::interleaved);
  }
  // A reduced grid reads interleaved strips (the downsampler), whatever the exact part.
  opt.lmax = 16;
  shbake::envmap::QualityOptions capped;
  capped.max_resolution = 68;
  const shbake::envmap::LatLongLayout large(2048, 1024);
  const QualityIntegrator reduced(ProjectionMethod::automatic, large, opt, capped, "m");
  REQUIRE(reduced.reduced());
  CHECK(reduced.strip_layout() == RgbLayout::interleaved);
}

}  // namespace t_unit_bake_project_map_test
