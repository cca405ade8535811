// SPDX-License-Identifier: MIT
// `shbake irradiance` with several --target: one projection, one file per target named by
// {target} in -o (and --shader-output), every file claimed before any work and listed in
// the depfile and the run report; each file is byte for byte what a run of that target
// alone writes.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_irradiance_targets_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;

namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string small_map(const t::TempDir& dir) {
  const std::string map = dir.file("sky.exr");
  t::write_image(map, 64, 32, t::render_latlong(64, 32, [](shbake::Vec3 d) {
    return t::Rgb{1.0 + 0.5 * d.y, 0.8 + 0.2 * d.x, 0.6 + 0.1 * d.z};
  }));
  return map;
}

}  // namespace

TEST_CASE("irradiance park.hdr --target three --target unity writes both from one projection, verify reads them",
          "[cli][irradiance][targets][hdri]") {
  const auto park_map = t::real_map("polyhaven-1k-hdr/park.hdr");
  if (!park_map) return;
  t::TempDir dir;
  const std::string park = park_map->string();
  const std::string pattern = dir.file("park.{target}.json");
  const std::string three = dir.file("park.three.json"), unity = dir.file("park.unity.json");
  const std::string depfile = dir.file("park.d"), report = dir.file("report.json");
  const t::RunResult r = t::run_shbake({"irradiance", park, "--target", "three", "--target", "unity", "-o", pattern,
                                        "--depfile", depfile, "--report", report});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // Each file is what a run of its target alone writes (the independent expectation).
  for (const auto& [target, path] : std::vector<std::pair<std::string, std::string>>{{"three", three}, {"unity", unity}}) {
    INFO(target);
    const std::string alone = dir.file("alone." + target + ".json");
    REQUIRE(t::run_shbake({"irradiance", park, "--target", target, "-o", alone}).exit_code == 0);
    CHECK(t::read_bytes(path) == t::read_bytes(alone));
  }
  SHBAKE_CHECK_SCHEMA(t::read_bytes(unity), "irradiance-targets.schema.json");
  CHECK_FALSE(std::filesystem::exists(pattern));

  // Read and projected once: the note of the layout chosen is made when the map is opened
  // for the projection, and the error estimate (and its warning) while it is projected;
  // each appears once, not once per target.
  CHECK(count_of(r.err, "park.hdr: layout latlong") == 1);
  CHECK(count_of(r.err, "misleads") == 1);
  const auto rep = nlohmann::json::parse(t::read_bytes(report));
  SHBAKE_CHECK_SCHEMA(rep.dump(), "report.schema.json");
  int layout_notes = 0;
  for (const auto& n : rep["notes"]) layout_notes += count_of(n.get<std::string>(), "layout latlong");
  CHECK(layout_notes == 1);
  REQUIRE(rep["inputs"].size() == 1);  // the map, read once
  // The report and the depfile list every output, the -o files in the order given.
  REQUIRE(rep["outputs"].size() == 2);
  CHECK(rep["outputs"][0]["path"] == three);
  CHECK(rep["outputs"][1]["path"] == unity);
  CHECK(t::read_bytes(depfile).rfind(three + " " + unity + ": \\\n  " + park + "\n", 0) == 0);

  // verify compares each in its own frame and scale: exit 0, or 7 only when a --max-error
  // is exceeded (none is given here).
  for (const std::string& file : {unity, three}) {
    INFO(file);
    const t::RunResult v = t::run_shbake({"verify", park, file});
    INFO(v.err);
    CHECK(v.exit_code == 0);
    CHECK(v.out.find("irradiance") != std::string::npos);
  }
}

TEST_CASE("irradiance --target takes a comma list, once per target, with {target} in -o and --shader-output",
          "[cli][irradiance][targets]") {
  t::TempDir dir;
  const std::string map = small_map(dir);
  // A comma list and a repeated option are the same request; a target given twice is one.
  REQUIRE(t::run_shbake({"irradiance", map, "--target", "three,unity", "-o", dir.file("a.{target}.json")}).exit_code ==
          0);
  REQUIRE(t::run_shbake({"irradiance", map, "--target", "unity", "--target", "three,unity", "-o",
                         dir.file("b.{target}.json")})
              .exit_code == 0);
  for (const char* target : {"three", "unity"}) {
    CHECK(t::read_bytes(dir.file(std::string("a.") + target + ".json")) ==
          t::read_bytes(dir.file(std::string("b.") + target + ".json")));
  }
  // A shader per target, named after each -o file by default or by --shader-output.
  const t::RunResult s = t::run_shbake({"-q", "irradiance", map, "--target", "native,filament", "-o",
                                        dir.file("c.{target}.out"), "--shader", "glsl", "--depfile", dir.file("c.d")});
  INFO(s.err);
  REQUIRE(s.exit_code == 0);
  for (const char* name : {"c.native.out", "c.filament.out", "c.native.glsl", "c.filament.glsl"}) {
    CHECK(std::filesystem::exists(dir.file(name)));
  }
  CHECK(t::read_bytes(dir.file("c.d")).rfind(dir.file("c.native.out") + " " + dir.file("c.filament.out") + " ", 0) == 0);
  REQUIRE(t::run_shbake({"irradiance", map, "--target", "three,godot", "-o", dir.file("d.{target}.json"), "--shader",
                         "hlsl", "--shader-output", dir.file("d.{target}.hlsl")})
              .exit_code == 0);
  CHECK(std::filesystem::exists(dir.file("d.three.hlsl")));
  CHECK(std::filesystem::exists(dir.file("d.godot.hlsl")));
  // One target may use {target} too.
  REQUIRE(t::run_shbake({"irradiance", map, "--target", "babylon", "-o", dir.file("e.{target}.json")}).exit_code == 0);
  CHECK(std::filesystem::exists(dir.file("e.babylon.json")));
}

TEST_CASE("irradiance with several targets refuses one file for all of them, and outputs on one file, before any work",
          "[cli][irradiance][targets][output-safety]") {
  t::TempDir dir;
  const std::string map = small_map(dir);
  const auto refused = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), {"irradiance", map});
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
    CHECK(r.err.find(message) != std::string::npos);
  };
  refused({"--target", "three,unity", "-o", dir.file("one.json")},
          "-o " + dir.file("one.json") + ": one file for 2 targets; put {target} in it");
  refused({"--target", "three,unity", "-o", "-"}, "-o -: one file for 2 targets");
  refused({"--target", "three,unity", "-o", dir.file("{target}.json"), "--shader", "glsl", "--shader-output",
           dir.file("one.glsl")},
          "--shader-output " + dir.file("one.glsl") + ": one file for 2 targets");
  refused({"--target", "three,unity", "-o", dir.file("{target}.json"), "--target-axes", "x,y,z"},
          "--target-axes replaces one target's frame");
  refused({"--target", "three", "-o", dir.file("{target}.json"), "--native-output", dir.file("n.{target}.json")},
          "--native-output " + dir.file("n.{target}.json") + ": the native file is one for every target");
  // The expansion of -o is claimed like any output: not on another output of the run.
  refused({"--target", "three,unity", "-o", dir.file("{target}.json"), "--native-output", dir.file("unity.json")},
          "-o " + dir.file("unity.json") + ": is the same file as --native-output " + dir.file("unity.json"));
  refused({"--target", "three,unity", "-o", dir.file("{target}.json"), "--shader", "glsl", "--shader-output",
           dir.file("{target}.json")},
          "is the same file as");
  // Nor on the input.
  const std::string copy = dir.file("three.exr");
  std::filesystem::copy_file(map, copy);
  const t::RunResult on_input = t::run_shbake({"irradiance", copy, "--target", "three,unity", "-o", dir.file("{target}.exr")});
  CHECK(on_input.exit_code == static_cast<int>(ExitCode::usage));
  CHECK(on_input.err.find("-o " + copy + ": is the same file as") != std::string::npos);
  // Nothing was written by any refused run.
  std::vector<std::string> left = dir.entries();
  std::sort(left.begin(), left.end());
  CHECK(left == std::vector<std::string>{"sky.exr", "three.exr"});
}

}  // namespace t_cli_irradiance_targets_cli_test
