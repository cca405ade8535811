// SPDX-License-Identifier: MIT
// JSON inputs end to end: the bounds of every JSON reader (exit 3, one line, nothing
// written), byte-order marks, and coefficient files in another convention.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_cli_json_input_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;
using Json = nlohmann::json;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

// A coefficient file of the sample map (lmax 2) at `path`.
Json project_sample(const std::string& path) {
  const t::RunResult r = t::run_shbake({"-q", "project", sample_map(), "-o", path, "--lmax", "2"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return Json::parse(t::read_bytes(path));
}

// `text` (a JSON object) with "extra": VALUE inserted after the opening brace of the first
// occurrence of `member` ("{" for the top level).
std::string insert_member(const std::string& text, const std::string& member, const std::string& value) {
  const auto at = text.find(member);
  REQUIRE(at != std::string::npos);
  const auto brace = text.find('{', at);
  return text.substr(0, brace + 1) + "\"extra\": " + value + "," + text.substr(brace + 1);
}

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

void check_refused(const t::RunResult& r, ExitCode code, const std::string& needle, const t::TempDir& dir,
                   std::size_t files) {
  INFO(r.err);
  CHECK(r.exit_code == static_cast<int>(code));
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
  CHECK(dir.entries().size() == files);         // nothing written
}

}  // namespace

TEST_CASE("JSON nested 100,000 deep is refused by every reader with exit 3, not a crash",
          "[cli][json][limits]") {
  t::TempDir dir;
  const std::string good = t::read_bytes((project_sample(dir.file("c.json")), dir.file("c.json")));
  // Inside `convention`: the part of the tree a reader copies (the copy overflowed the stack).
  const std::string deep = dir.file("deep.json");
  t::write_bytes(deep, insert_member(good, "\"convention\"", nested(100'000)));
  const std::string limit = "deep.json: reading SH coefficients: nesting deeper than the limit of 64 levels";
  const std::string out = dir.file("out.json");
  check_refused(t::run_shbake({"rotate", deep, "-o", out, "--rotation", "axes:x,y,z"}), ExitCode::invalid_input,
                limit, dir, 2);
  check_refused(t::run_shbake({"irradiance", deep, "-o", out}), ExitCode::invalid_input, limit, dir, 2);
  check_refused(t::run_shbake({"verify", sample_map(), deep}), ExitCode::invalid_input, limit, dir, 2);

  const std::string manifest = dir.file("scene.json");
  t::write_bytes(manifest, R"({"format": "shbake.manifest", "schema_version": 1, "output": "out", "x": )" +
                               nested(100'000) + R"(, "environments": [{"name": "sky", "path": "sky.exr"}]})");
  check_refused(t::run_shbake({"bake", manifest}), ExitCode::invalid_input,
                "scene.json: reading the manifest: nesting deeper than the limit of 64 levels", dir, 3);

  const std::string list = dir.file("list.json");
  t::write_bytes(list, R"({"rotations": [{"name": "a", "rotation": "quat:1,0,0,0", "x": )" + nested(100'000) +
                           "}]}");
  check_refused(t::run_shbake({"rotation-table", "--kind", "matrices", "--rotations", list, "-o", out}),
                ExitCode::invalid_input, "list.json: reading the rotation list: nesting deeper than the limit", dir,
                4);
}

TEST_CASE("irradiance and rotate read coefficient files that start with a UTF-8 byte-order mark",
          "[cli][json]") {
  t::TempDir dir;
  project_sample(dir.file("c.json"));
  const std::string bom = dir.file("bom.json");
  t::write_bytes(bom, "\xEF\xBB\xBF" + t::read_bytes(dir.file("c.json")));
  for (const std::string& in : {dir.file("c.json"), bom}) {
    const t::RunResult r = t::run_shbake({"-q", "irradiance", in, "-o", in + ".e.json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  // The same irradiance but for the input's name and hash.
  const Json plain = Json::parse(t::read_bytes(dir.file("c.json") + ".e.json"));
  const Json marked = Json::parse(t::read_bytes(bom + ".e.json"));
  CHECK(plain["coefficients"] == marked["coefficients"]);
  const t::RunResult r = t::run_shbake({"-q", "rotate", bom, "-o", dir.file("r.json"), "--rotation", "axes:x,y,z"});
  CHECK(r.exit_code == 0);
}

TEST_CASE("rotate converts a 4pi-normalised file, refuses an unknown normalisation (4) and kind (3)",
          "[cli][json][convention]") {
  t::TempDir dir;
  const Json native = project_sample(dir.file("c.json"));
  const double k = std::sqrt(4 * std::numbers::pi);  // Y'_lm = sqrt(4 pi) Y_lm
  Json foreign = native;
  foreign["convention"]["normalization"] = "4pi";
  for (auto& row : foreign["coefficients"]) {
    for (auto& v : row) v = v.get<double>() / k;
  }
  t::write_bytes(dir.file("4pi.json"), foreign.dump());
  const t::RunResult r =
      t::run_shbake({"-q", "rotate", dir.file("4pi.json"), "-o", dir.file("back.json"), "--rotation", "axes:x,y,z"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Json back = Json::parse(t::read_bytes(dir.file("back.json")));
  CHECK(back["convention"]["normalization"] == "orthonormal");
  for (std::size_t i = 0; i < native["coefficients"].size(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      // Divided by k in the test and multiplied back in the reader: 1e-15 relative.
      CHECK(back["coefficients"][i][c].get<double>() ==
            Approx(native["coefficients"][i][c].get<double>()).epsilon(1e-15).margin(1e-300));
    }
  }

  foreign["convention"]["normalization"] = "sqrt(4pi)";
  t::write_bytes(dir.file("odd.json"), foreign.dump());
  check_refused(t::run_shbake({"rotate", dir.file("odd.json"), "-o", dir.file("x.json"), "--rotation", "axes:x,y,z"}),
                ExitCode::unsupported,
                "odd.json: reading SH coefficients: convention.normalization 'sqrt(4pi)', which this version "
                "cannot convert exactly; it reads orthonormal, 4pi, schmidt and unnormalized",
                dir, 4);

  Json bogus = native;
  bogus["kind"] = "bogus";
  t::write_bytes(dir.file("bogus.json"), bogus.dump());
  check_refused(
      t::run_shbake({"rotate", dir.file("bogus.json"), "-o", dir.file("x.json"), "--rotation", "axes:x,y,z"}),
      ExitCode::invalid_input, "bogus.json: reading SH coefficients: field 'kind' is 'bogus', expected radiance", dir,
      5);
}

}  // namespace t_cli_json_input_cli_test
