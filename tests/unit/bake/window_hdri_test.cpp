// SPDX-License-Identifier: MIT
// Acceptance: --window nonnegative gives an irradiance >= 0 on a 181 x 360 sphere grid for
// every Poly Haven 1k map (the bundled one, all 18 with ../shared/hdri), at lmax 2 and lmax 8.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bake/irradiance.h"
#include "core/constants.h"
#include "sh/basis.h"
#include "sh/evaluate.h"
#include "support/hdri.h"

namespace t_unit_bake_window_hdri_test {

using shbake::sh::ShCoeffs;

namespace {

std::vector<double> grid_min(const ShCoeffs& f) {
  constexpr int kLat = 181, kLon = 360;  // one-degree grid incl. both poles
  std::vector<double> best(static_cast<std::size_t>(f.channels()), std::numeric_limits<double>::infinity());
  const shbake::sh::Basis basis(f.lmax());
  std::vector<double> scratch(static_cast<std::size_t>(basis.size())), out(best.size());
  for (int i = 0; i < kLat; ++i) {
    const double theta = shbake::kPi * i / (kLat - 1);
    for (int j = 0; j < kLon; ++j) {
      const double phi = 2 * shbake::kPi * j / kLon;
      shbake::sh::evaluate(f, basis,
                           {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)},
                           scratch, out);
      for (std::size_t c = 0; c < best.size(); ++c) best[c] = std::min(best[c], out[c]);
    }
  }
  return best;
}

ShCoeffs truncate(const ShCoeffs& c, int lmax) {
  ShCoeffs out(lmax, c.channels());
  for (int i = 0; i < out.size(); ++i) {
    for (int ch = 0; ch < c.channels(); ++ch) out(i, ch) = c(i, ch);
  }
  return out;
}

}  // namespace

TEST_CASE("window nonnegative: irradiance >= 0 for every polyhaven map at lmax 2 and 8",
          "[bake][window][hdri]") {
  const shbake::test::RealMaps real = shbake::test::real_maps();
  std::vector<std::filesystem::path> maps;
  for (const auto& m : real.maps) {
    if (m.name.rfind("polyhaven-1k-hdr/", 0) == 0) maps.push_back(m.path);
  }
  REQUIRE(maps.size() == (real.shared ? 18u : 1u));
  int windowed = 0;
  for (const auto& path : maps) {
    // One projection at lmax 8; lmax 2 is its truncation (the pipeline's last stage is the
    // same function either way).
    shbake::bake::MapInput in;
    in.path = path.string();
    shbake::envmap::ProjectOptions project;
    project.lmax = 8;
    const auto map = shbake::bake::project_map(in, project);
    for (int lmax : {2, 8}) {
      shbake::bake::IrradianceOptions opt;
      opt.lmax = lmax;
      opt.window.kind = shbake::sh::WindowKind::nonnegative;
      shbake::io::IrradianceDocument doc;
      shbake::bake::finish_irradiance(truncate(map.document.coeffs, lmax), opt, doc);
      const auto mins = grid_min(doc.coeffs);
      INFO(path.filename().string() << " lmax " << lmax << ": window applied " << doc.window.applied << ", min "
                                    << mins[0] << " " << mins[1] << " " << mins[2]);
      for (double m : mins) CHECK(m >= 0.0);
      for (double m : doc.window.min_after) CHECK(m >= 0.0);
      if (doc.window.applied) {
        ++windowed;
        bool was_negative = false;
        for (double m : doc.window.min_before) was_negative = was_negative || m < 0;
        CHECK(was_negative);
      }
    }
  }
  WARN(windowed << " of " << 2 * maps.size() << " polyhaven bakes needed a window");
}

}  // namespace t_unit_bake_window_hdri_test
