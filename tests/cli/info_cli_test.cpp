// SPDX-License-Identifier: MIT
// `shbake info` end to end: statistics against the test's own sums over the pixels it wrote,
// the weighted mean against L00 of `project` (a second algorithm), and the JSON schema.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_info_cli_test {

namespace t = shbake::test;
using nlohmann::json;

namespace {

json info_json(const std::vector<std::string>& args) {
  std::vector<std::string> full{"info", "--json"};
  full.insert(full.end(), args.begin(), args.end());
  const t::RunResult r = t::run_shbake(full);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "info.schema.json");
  return json::parse(r.out);
}

}  // namespace

TEST_CASE("info reports header, layout, statistics and the weighted mean of a synthetic map",
          "[cli][info]") {
  t::TempDir dir;
  const int w = 64, h = 32;
  // R = 1 + y (direction's up component), G = x-ramp of the column, B = 2; a few bad texels.
  std::vector<float> img = t::render_latlong(w, h, [](shbake::Vec3 d) { return t::Rgb{1 + d.y, 0, 2}; });
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) img[static_cast<std::size_t>((y * w + x) * 3 + 1)] = static_cast<float>(x) - 10.0f;
  }
  img[(3 * w + 5) * 3 + 0] = std::nanf("");
  img[(7 * w + 9) * 3 + 2] = std::numeric_limits<float>::infinity();
  const std::string path = dir.file("map.exr");
  t::write_image(path, w, h, img);

  const json j = info_json({path});
  CHECK(j["image"]["width"] == w);
  CHECK(j["image"]["height"] == h);
  CHECK(j["image"]["format"] == "openexr");
  CHECK(j["image"]["channels"].size() == 3);
  CHECK(j["image"]["channels"][0]["type"] == "float");
  CHECK(j["layout"]["name"] == "latlong");
  CHECK(j["layout"]["source"] == "aspect ratio");
  CHECK(j["color_space"]["source"].is_string());
  const json& s = j["statistics"];
  CHECK(s["texels"] == w * h);
  CHECK(s["nan_texels"] == 1);
  CHECK(s["inf_texels"] == 1);
  CHECK(s["negative_texels"] == 10 * h);  // G < 0 for x < 10

  // The test's own sums over what it wrote (float data, sums in long double).
  long double sum[3] = {}, wsum[3] = {}, omega = 0;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  long long finite[3] = {};
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int y = 0; y < h; ++y) {
    const long double band = (2 * pi / w) * (std::cos(pi * y / h) - std::cos(pi * (y + 1) / h));
    for (int x = 0; x < w; ++x) {
      const float* px = &img[static_cast<std::size_t>((y * w + x) * 3)];
      bool all = true;
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(px[c])) {
          all = false;
          continue;
        }
        sum[c] += px[c];
        ++finite[c];
        lo[c] = std::min(lo[c], static_cast<double>(px[c]));
        hi[c] = std::max(hi[c], static_cast<double>(px[c]));
      }
      if (!all) continue;  // --nonfinite error (the default): left out of the mean
      for (int c = 0; c < 3; ++c) wsum[c] += px[c] * band;
      omega += band;
    }
  }
  for (int c = 0; c < 3; ++c) {
    const json& ch = s["channels"][c];
    INFO("channel " << c);
    CHECK(ch["finite"] == finite[c]);
    CHECK(ch["min"].get<double>() == lo[c]);
    CHECK(ch["max"].get<double>() == hi[c]);
    // Double sums against long double: rounding only.
    CHECK(ch["mean"].get<double>() == Approx(static_cast<double>(sum[c] / finite[c])).epsilon(1e-13));
    CHECK(j["radiance"]["weighted_mean"][c].get<double>() ==
          Approx(static_cast<double>(wsum[c] / omega)).epsilon(1e-13));
  }
  CHECK(j["radiance"]["solid_angle_sum"].get<double>() == Approx(static_cast<double>(omega)).epsilon(1e-13));
  CHECK(j["radiance"]["texels"] == w * h - 2);

  // --nonfinite zero puts the two repaired texels back into the mean (as zeros).
  const json z = info_json({path, "--nonfinite", "zero"});
  CHECK(z["radiance"]["texels"] == w * h);
  CHECK(z["radiance"]["solid_angle_sum"].get<double>() == Approx(4 * M_PI).epsilon(1e-14));
  CHECK(z["statistics"]["nan_texels"] == 1);  // statistics stay those of the file
}

TEST_CASE("info text names the layout and why, and an unknown layout is reported, not fatal",
          "[cli][info]") {
  t::TempDir dir;
  t::write_image(dir.file("ll.exr"), 64, 32, std::vector<float>(64 * 32 * 3, 0.5f));
  const t::RunResult r = t::run_shbake({"info", dir.file("ll.exr")});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("layout:         latlong (aspect ratio 2:1)") != std::string::npos);
  CHECK(r.out.find("mean radiance:  0.5, 0.5, 0.5") != std::string::npos);

  t::write_image(dir.file("wide.exr"), 96, 32, std::vector<float>(96 * 32 * 3, 1.0f));
  const t::RunResult wide = t::run_shbake({"info", dir.file("wide.exr")});
  REQUIRE(wide.exit_code == 0);
  CHECK(wide.out.find("layout:         unknown: ") != std::string::npos);
  CHECK(wide.out.find("no layout has a 3:1 shape") != std::string::npos);
  const json j = info_json({dir.file("wide.exr")});
  CHECK(j["layout"]["name"].is_null());
  CHECK(j["radiance"]["weighted_mean"].is_null());
  // With the layout given, the mean is known again.
  CHECK(info_json({dir.file("wide.exr"), "--layout", "latlong"})["radiance"]["weighted_mean"][1] ==
        Approx(1.0).epsilon(1e-14));
  // -o writes the report to a file.
  const t::RunResult to_file = t::run_shbake({"info", "--json", dir.file("ll.exr"), "-o", dir.file("r.json")});
  REQUIRE(to_file.exit_code == 0);
  CHECK(to_file.out.empty());
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("r.json")), "info.schema.json");
}

TEST_CASE("info's weighted mean on real cube and lat-long maps is L00 / (2 sqrt(pi)) of project",
          "[cli][info][hdri]") {
  // Two algorithms: info's plain weighted sum and project's SH accumulation. Both use the
  // same solid angles, so they agree to rounding (1e-12 relative).
  for (const char* f : {"openexr-images/WavyLinesCube.exr", "polyhaven-512-dwab-exr/sky.exr",  // bundled
                        "openexr-images/KernerEnvCube.exr", "openexr-images/StageEnvLatLong.exr"}) {
    INFO(f);
    const auto file = t::real_map(f);
    if (!file) continue;
    const std::string map = file->string();
    const json info = info_json({map});
    const t::RunResult p = t::run_shbake({"project", map, "-o", "-", "--lmax", "0"});
    REQUIRE(p.exit_code == 0);
    const json c = json::parse(p.out);
    CHECK(info["layout"]["name"] == c["source"]["layout"]);
    CHECK(info["layout"]["source"] == c["source"]["layout_source"]);
    for (int ch = 0; ch < 3; ++ch) {
      const double l00 = c["coefficients"][0][ch].get<double>();
      CHECK(info["radiance"]["weighted_mean"][ch].get<double>() ==
            Approx(l00 / (2 * std::sqrt(M_PI))).epsilon(1e-12));
    }
  }
  // Tiled, MIP-mapped cubes with an envmap attribute; Kerner's is RGBA (A = 1).
  for (const auto& [f, channels] : {std::pair{"openexr-images/WavyLinesCube.exr", 3u},
                                    std::pair{"openexr-images/KernerEnvCube.exr", 4u}}) {
    INFO(f);
    const auto file = t::real_map(f);
    if (!file) continue;
    const json cube = info_json({file->string()});
    CHECK(cube["layout"]["reason"] == "EXR envmap attribute 'CubeFace Environment'");
    CHECK(cube["image"]["tiled"] == true);
    CHECK(cube["image"]["miplevels"].get<int>() > 1);
    CHECK(cube["image"]["channel_mapping"] == "R,G,B");
    CHECK(cube["image"]["channels"].size() == channels);
  }
}

TEST_CASE("values beyond the half-float range pass through reading and projection unchanged",
          "[cli][info]") {
  // A float EXR with texels at 1e5 (above half's 65504), 1e38 and the largest float: info
  // reports them exactly, and project's L00 is their weighted sum (the test's own, in long
  // double) / (2 sqrt(pi)), so nothing on the way clamped or rounded them through half.
  t::TempDir dir;
  const int w = 16, h = 8;
  std::vector<float> img(static_cast<std::size_t>(w * h * 3), 1.0f);
  const float big[3] = {1e5f, 1e38f, std::numeric_limits<float>::max()};
  for (int c = 0; c < 3; ++c) img[static_cast<std::size_t>((3 * w + 4) * 3 + c)] = big[c];
  const std::string path = dir.file("big.exr");
  t::write_image(path, w, h, img);
  const json j = info_json({path});
  for (int c = 0; c < 3; ++c) CHECK(j["statistics"]["channels"][c]["max"].get<double>() == static_cast<double>(big[c]));
  const t::RunResult p = t::run_shbake({"project", path, "-o", "-", "--lmax", "0", "--nonfinite", "clamp"});
  REQUIRE(p.exit_code == 0);
  const json c = json::parse(p.out);
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int ch = 0; ch < 3; ++ch) {
    long double sum = 0;
    for (int y = 0; y < h; ++y) {
      const long double band = (2 * pi / w) * (std::cos(pi * y / h) - std::cos(pi * (y + 1) / h));
      for (int x = 0; x < w; ++x) sum += img[static_cast<std::size_t>((y * w + x) * 3 + ch)] * band;
    }
    CHECK(c["coefficients"][0][ch].get<double>() ==
          Approx(static_cast<double>(sum / (2 * std::sqrt(pi)))).epsilon(1e-13));
  }
}

}  // namespace t_cli_info_cli_test
