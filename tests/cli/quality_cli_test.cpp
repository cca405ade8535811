// SPDX-License-Identifier: MIT
// --quality and --max-resolution on `shbake project` and `shbake irradiance`: the real
// binary on a synthetic map, checked against the documented grid rule, the exact flux and
// the reference bake.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_quality_cli_test {

namespace t = shbake::test;

namespace {

// Degrees <= 4 are the same texel sums at every quality, added in another order (the lanes
// of envmap::Projector depend on lmax) and written as shortest round-trip decimals: they
// agree to rounding, ~1e-15 of L00 for 0.5 M terms. 1e-12 leaves room and still fails if
// they came from a grid (errors ~1e-3 of L00 there).
constexpr double kExactDegreesTolerance = 1e-12;

// A 1024 x 512 sky with a bright patch: large enough for grids of 64 and 128 rows.
std::string write_sky(const t::TempDir& dir) {
  const std::string path = dir.file("sky.exr");
  t::write_image(path, 1024, 512, t::render_latlong(1024, 512, [](shbake::Vec3 d) {
                   const double sun = d.x > 0.95 ? 1e4 : 0.0;
                   return t::Rgb{1.0 + 0.5 * d.y + sun, 0.8 + sun, 0.6 - 0.2 * d.z + sun};
                 }));
  return path;
}

nlohmann::json run_json(const std::vector<std::string>& args, const std::string& schema) {
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, schema);
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("project --quality records the grid of the documented rule", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  // formats/conventions.md, "Quality": every texel for every degree, unless --max-resolution
  // caps the grid of the degrees above 4 and the map has >= 8 texels per grid cell.
  struct Case {
    std::vector<std::string> flags;
    std::string kind;
    int width, height;
    std::string method;  // of the degrees <= exact_lmax (envmap/quality_projection.h)
  };
  // With a grid, degrees <= 4 are integrated from every texel (exact_lmax 4) by the method
  // --method auto picks at that lmax: the row kernel; without one, the method of the whole
  // lmax (separable from lmax 5 on a lat-long map).
  const std::vector<Case> cases = {
      // The default, envmap::kDefaultQuality: auto, which is reference.
      {{"--lmax", "8"}, "source", 1024, 512, "separable"},
      {{"--quality", "auto", "--lmax", "8"}, "source", 1024, 512, "separable"},
      {{"--quality", "reference", "--lmax", "8"}, "source", 1024, 512, "separable"},
      {{"--quality", "reference", "--lmax", "8", "--max-resolution", "32"}, "latlong", 64, 32, "row-kernel"},
      {{"--quality", "auto", "--lmax", "8", "--max-resolution", "64"}, "latlong", 128, 64, "row-kernel"},
      {{"--quality", "auto", "--lmax", "4", "--max-resolution", "64"}, "source", 1024, 512, "row-kernel"},
      {{"--quality", "reference", "--lmax", "8", "--max-resolution", "64", "--method", "per-texel"}, "latlong", 128,
       64, "per-texel"},
      // 2 x 128^2 cells: 16 texels each, enough; 2 x 4096^2 is more cells than texels.
      {{"--quality", "reference", "--lmax", "8", "--max-resolution", "128"}, "latlong", 256, 128, "row-kernel"},
      {{"--quality", "reference", "--lmax", "8", "--max-resolution", "4096"}, "source", 1024, 512, "separable"},
  };
  const nlohmann::json ref = run_json({"project", sky, "-o", "-", "--quality", "reference", "--lmax", "8"},
                                      "sh-coefficients.schema.json");
  for (const Case& c : cases) {
    std::vector<std::string> args{"project", sky, "-o", "-"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    INFO(c.width << "x" << c.height << " " << c.flags.size());
    const nlohmann::json j = run_json(args, "sh-coefficients.schema.json");
    const auto& p = j["projection"];
    CHECK(p["quality"] == "reference");  // auto, as it resolved
    CHECK(p["method"] == c.method);
    CHECK(p["grid"]["kind"] == c.kind);
    CHECK(p["grid"]["width"] == c.width);
    CHECK(p["grid"]["height"] == c.height);
    CHECK(p["texels"] == 1024 * 512);  // every source texel is integrated, at any setting
    CHECK(p.contains("max_resolution") == (c.flags.size() > 4 && c.flags[4] == "--max-resolution"));
    CHECK(p["exact_lmax"] == (c.kind == "source" ? j["lmax"].get<int>() : 4));
    // Degrees <= 4 are the exact projection, as in the reference bake.
    for (int i = 0; i < 25; ++i) {
      for (int ch = 0; ch < 3; ++ch) {
        const double a = j["coefficients"][i][ch].get<double>(), b = ref["coefficients"][i][ch].get<double>();
        CHECK(std::fabs(a - b) <= kExactDegreesTolerance * ref["coefficients"][0][ch].get<double>());
      }
    }
  }
}

TEST_CASE("project --quality auto is reference on lat-long maps and cubes, byte for byte", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  // A vertical strip of six 256 x 256 faces (strip-v by its 1:6 aspect), 393 216 texels:
  // large enough for a grid at lmax 8 if auto chose one. The content only has to be
  // positive and uneven.
  constexpr int kFace = 256;
  std::vector<float> strip(static_cast<std::size_t>(kFace) * 6 * kFace * 3);
  for (std::size_t i = 0; i < strip.size(); ++i) strip[i] = 1.0f + static_cast<float>((i * 7919) % 1000) / 250.0f;
  const std::string cube = dir.file("cube.exr");
  t::write_image(cube, kFace, 6 * kFace, strip);
  for (const std::string& map : {sky, cube}) {
    INFO(map);
    const t::RunResult automatic = t::run_shbake({"project", map, "-o", "-", "--lmax", "8"});
    const t::RunResult chosen = t::run_shbake({"project", map, "-o", "-", "--lmax", "8", "--quality", "reference"});
    REQUIRE(automatic.exit_code == 0);
    REQUIRE(chosen.exit_code == 0);
    SHBAKE_CHECK_SCHEMA(automatic.out, "sh-coefficients.schema.json");
    const nlohmann::json j = nlohmann::json::parse(automatic.out);
    CHECK(j["projection"]["quality"] == "reference");
    CHECK(j["projection"]["grid"]["kind"] == "source");
    CHECK(automatic.out == chosen.out);  // the same bake, byte for byte
  }
  const nlohmann::json b = nlohmann::json::parse(t::run_shbake({"project", cube, "-o", "-", "--lmax", "8"}).out);
  CHECK(b["source"]["layout"] == "strip-v");
  CHECK(b["projection"]["method"] == "per-texel");  // a cube's exact path
}

TEST_CASE("project and irradiance refuse --quality draft and balanced, naming what to use instead", "[cli][quality]") {
  // envmap/quality.h: neither was as fast as its bar on any layout, so neither is offered;
  // the name is not taken as another setting.
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  for (const std::string command : {"project", "irradiance"}) {
    for (const std::string removed : {"draft", "balanced"}) {
      INFO(command << " --quality " << removed);
      const t::RunResult r =
          t::run_shbake({command, sky, "-o", dir.file("out.json"), "--lmax", "8", "--quality", removed});
      CHECK(r.exit_code == static_cast<int>(shbake::cli::ExitCode::usage));
      CHECK_THAT(r.err, Catch::Contains("--quality") && Catch::Contains("'" + removed + "' is not offered") &&
                            Catch::Contains("use --quality reference (what auto gives), or --max-resolution N"));
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') <= 2);  // the message and a --help hint at most
    }
  }
  CHECK(dir.entries() == std::vector<std::string>{"sky.exr"});
}

TEST_CASE("project with a grid cap is identical for any --threads", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  for (const std::string rows : {"64", "128"}) {
    INFO("--max-resolution " << rows);
    std::string first;
    for (const std::string threads : {"1", "2", "3", "0"}) {
      const t::RunResult r = t::run_shbake(
          {"project", sky, "-o", "-", "--max-resolution", rows, "--lmax", "6", "--threads", threads});
      INFO("--threads " << threads << ": " << r.err);
      REQUIRE(r.exit_code == 0);
      if (first.empty()) {
        first = r.out;
        CHECK(nlohmann::json::parse(r.out)["projection"]["grid"]["kind"] == "latlong");
      }
      CHECK(r.out == first);
    }
  }
}

TEST_CASE("irradiance takes --quality and --max-resolution and records them", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  const nlohmann::json d = run_json({"irradiance", sky, "-o", "-", "--max-resolution", "64", "--lmax", "6"},
                                    "irradiance.schema.json");
  const nlohmann::json r = run_json({"irradiance", sky, "-o", "-", "--quality", "reference", "--lmax", "6"},
                                    "irradiance.schema.json");
  CHECK(d["projection"]["quality"] == "reference");
  CHECK(d["projection"]["grid"]["height"] == 64);
  CHECK(d["projection"]["exact_lmax"] == 4);
  CHECK(r["projection"]["grid"]["kind"] == "source");
  // E_lm = A_l L_lm for l <= 4 comes from the exact projection with or without a grid (to rounding).
  for (int i = 0; i < 25; ++i) {
    for (int ch = 0; ch < 3; ++ch) {
      const double a = d["coefficients"][i][ch].get<double>(), b = r["coefficients"][i][ch].get<double>();
      CHECK(std::fabs(a - b) <= kExactDegreesTolerance * r["coefficients"][0][ch].get<double>());
    }
  }
}

TEST_CASE("bad --quality and --max-resolution values are usage errors", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--quality", "fast"}, {"--max-resolution", "0"}, {"--max-resolution", "x"}}) {
    std::vector<std::string> args{"project", sky, "-o", dir.file("out.json")};
    args.insert(args.end(), bad.begin(), bad.end());
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(shbake::cli::ExitCode::usage));
    CHECK(r.err.find(bad[0]) != std::string::npos);
  }
  CHECK(dir.entries() == std::vector<std::string>{"sky.exr"});
}

TEST_CASE("project refuses a --max-resolution below lmax + 1, naming the minimum, and uses lmax + 1",
          "[cli][quality]") {
  // envmap/quality.h "Minimum height": a lat-long grid of H rows carries degrees up to
  // H - 1, so lmax 32 needs 33 rows; a cap of 1 used to give 96 % error above degree 4 with
  // exit 0. Degrees <= 4 never use a grid, so any cap is fine up to lmax 4.
  t::TempDir dir;
  const std::string sky = write_sky(dir), out = dir.file("out.json");
  for (const auto& [lmax, cap] : std::vector<std::pair<int, int>>{{32, 1}, {32, 32}, {8, 8}, {5, 5}}) {
    const t::RunResult r = t::run_shbake({"project", sky, "-o", out, "--lmax", std::to_string(lmax), "--max-resolution",
                                          std::to_string(cap), "--quality", "reference"});
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(shbake::cli::ExitCode::usage));
    CHECK(r.err.find("max_resolution " + std::to_string(cap) + " is too coarse for lmax " + std::to_string(lmax)) !=
          std::string::npos);
    CHECK(r.err.find("at least " + std::to_string(lmax + 1) + " rows") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  for (const auto& [lmax, cap] : std::vector<std::pair<int, int>>{{32, 33}, {8, 9}, {4, 1}}) {
    INFO("lmax " << lmax << ", cap " << cap);
    const auto j = run_json({"project", sky, "-o", "-", "--lmax", std::to_string(lmax), "--max-resolution",
                             std::to_string(cap)},
                            "sh-coefficients.schema.json");
    CHECK(j["projection"]["max_resolution"] == cap);
    CHECK(j["projection"]["grid"]["kind"] == (lmax > 4 ? "latlong" : "source"));
    if (lmax > 4) CHECK(j["projection"]["grid"]["height"] == cap);
  }
}

}  // namespace t_cli_quality_cli_test
