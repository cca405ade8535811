// SPDX-License-Identifier: MIT
// --quality and --max-resolution on `shbake project` and `shbake irradiance`: the real
// binary on a synthetic map, checked against the documented grid rule, the exact flux and
// the reference bake.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t = shbake::test;

namespace {

// A 1024 x 512 sky with a bright patch: large enough for draft and balanced to reduce it.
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
  // formats/conventions.md, "Quality": draft max(4 (lmax+1), 64) rows, balanced max(8 (lmax+1), 128).
  struct Case {
    std::vector<std::string> flags;
    std::string quality, kind;
    int width, height;
  };
  const std::vector<Case> cases = {
      {{"--quality", "reference"}, "reference", "source", 1024, 512},
      {{"--quality", "balanced"}, "balanced", "latlong", 256, 128},
      {{"--quality", "draft"}, "draft", "latlong", 128, 64},
      {{"--quality", "draft", "--lmax", "20"}, "draft", "latlong", 168, 84},
      {{"--quality", "reference", "--max-resolution", "32"}, "reference", "latlong", 64, 32},
      {{"--quality", "balanced", "--max-resolution", "4096"}, "balanced", "latlong", 256, 128},
  };
  const nlohmann::json ref = run_json({"project", sky, "-o", "-", "--quality", "reference"},
                                      "sh-coefficients.schema.json");
  for (const Case& c : cases) {
    std::vector<std::string> args{"project", sky, "-o", "-"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    INFO(c.quality << " " << c.width << "x" << c.height);
    const nlohmann::json j = run_json(args, "sh-coefficients.schema.json");
    const auto& p = j["projection"];
    CHECK(p["quality"] == c.quality);
    CHECK(p["grid"]["kind"] == c.kind);
    CHECK(p["grid"]["width"] == c.width);
    CHECK(p["grid"]["height"] == c.height);
    CHECK(p["texels"] == 1024 * 512);  // every source texel is integrated, at any quality
    CHECK(p.contains("max_resolution") == (c.flags.size() > 2 && c.flags[2] == "--max-resolution"));
    // The flux is kept exactly: L00 equals the reference bake's to rounding (1e-12).
    for (int ch = 0; ch < 3; ++ch) {
      const double a = j["coefficients"][0][ch].get<double>();
      const double b = ref["coefficients"][0][ch].get<double>();
      CHECK(std::fabs(a - b) <= 1e-12 * std::fabs(b));
    }
  }
}

TEST_CASE("project at draft quality is identical for --threads 1 and 2", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  const t::RunResult one = t::run_shbake({"project", sky, "-o", "-", "--quality", "draft", "--lmax", "6", "--threads", "1"});
  const t::RunResult two = t::run_shbake({"project", sky, "-o", "-", "--quality", "draft", "--lmax", "6", "--threads", "2"});
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  CHECK(one.out == two.out);
}

TEST_CASE("irradiance takes --quality and records it", "[cli][quality]") {
  t::TempDir dir;
  const std::string sky = write_sky(dir);
  const nlohmann::json d = run_json({"irradiance", sky, "-o", "-", "--quality", "draft"},
                                    "irradiance.schema.json");
  const nlohmann::json r = run_json({"irradiance", sky, "-o", "-", "--quality", "reference"},
                                    "irradiance.schema.json");
  CHECK(d["projection"]["quality"] == "draft");
  CHECK(d["projection"]["grid"]["height"] == 64);
  CHECK(r["projection"]["grid"]["kind"] == "source");
  // E00 = pi L00 carries the exact flux at any quality.
  for (int ch = 0; ch < 3; ++ch) {
    const double a = d["coefficients"][0][ch].get<double>(), b = r["coefficients"][0][ch].get<double>();
    CHECK(std::fabs(a - b) <= 1e-12 * std::fabs(b));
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
