// SPDX-License-Identifier: MIT
// The build-system examples run for real: examples/ninja with Ninja (a clean build, a no-op
// run, a rebuild of exactly what one changed map feeds) and examples/cmake configured and
// built by CMake with its Ninja generator. Each runs in a copy of the repository's layout in
// a temporary folder, with a synthetic sky map written by the test.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>

#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_cli_bake_examples_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

void write_sky(const std::string& path, double gain) {
  t::write_image(path, 32, 16, t::render_latlong(32, 16, [gain](shbake::Vec3 d) {
                   return t::Rgb{gain * (1.2 + d.y), gain * (1.0 + 0.4 * d.z), gain};
                 }));
}

// The repository layout the examples expect: data/sample/studio.exr and examples/NAME.
fs::path copy_example(const t::TempDir& dir, const std::string& name) {
  fs::create_directories(dir.path() / "data/sample");
  fs::copy_file(t::source_dir() + "/data/sample/studio.exr", dir.path() / "data/sample/studio.exr");
  const fs::path to = dir.path() / "examples" / name;
  fs::create_directories(to);
  fs::copy(fs::path(t::source_dir()) / "examples" / name, to, fs::copy_options::recursive);
  fs::create_directories(to / "maps");
  write_sky((to / "maps/sky.exr").string(), 1.0);
  return to;
}

std::map<std::string, fs::file_time_type> mtimes(const fs::path& folder) {
  std::map<std::string, fs::file_time_type> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file()) out[e.path().filename().string()] = fs::last_write_time(e.path());
  }
  return out;
}

// Lines of Ninja's output that name a step it ran ("[2/7] IMPORT game/sky.unity.json").
std::vector<std::string> steps(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto close = line.find("] ");
    if (!line.empty() && line[0] == '[' && close != std::string::npos) out.push_back(line.substr(close + 2));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("examples/ninja: clean build, no-op run, and one changed map rebuilds only what it feeds",
          "[cli][bake][ninja]") {
  const auto ninja = t::find_tool("ninja", "ninja-build");
  if (!ninja) return;
  t::TempDir dir;
  const fs::path ex = copy_example(dir, "ninja");
  // The example's build.ninja with the shbake under test.
  t::write_bytes((ex / "build.ninja").string(), "shbake = " + t::shbake_exe() + "\ninclude bake.ninja\n");
  const auto run_ninja = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"-C", ex.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const t::RunResult r = t::run_program(*ninja, args);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    return r;
  };
  const std::vector<std::string> imports{"IMPORT game/floor.brdf.exr",   "IMPORT game/rotation-x90.bin",
                                         "IMPORT game/sky.radiance.json", "IMPORT game/sky.unity.json",
                                         "IMPORT game/studio.radiance.json", "IMPORT game/studio.unity.json"};
  std::vector<std::string> all = imports;
  all.insert(all.begin(), "BAKE scene.json");

  // 1. Clean build: the bake and every import.
  CHECK(steps(run_ninja({}).out) == all);
  SHBAKE_CHECK_SCHEMA(t::read_bytes((ex / "game/sky.unity.json").string()), "irradiance-targets.schema.json");
  SHBAKE_CHECK_SCHEMA(t::read_bytes((ex / "baked/studio.radiance.json").string()), "sh-coefficients.schema.json");
  SHBAKE_CHECK_SCHEMA(t::read_bytes((ex / "baked/sky.radiance.json").string()), "sh-coefficients.schema.json");
  SHBAKE_CHECK_SCHEMA(t::read_bytes((ex / "baked/floor.brdf.json").string()), "brdf-sh-texture.schema.json");
  CHECK(Json::parse(t::read_bytes((ex / "baked/studio.radiance.json").string()))["lmax"] ==
        Json::parse(t::read_bytes((ex / "baked/floor.brdf.json").string()))["lmax"]);
  CHECK(Json::parse(t::read_bytes((ex / "baked/sky.radiance.json").string()))["lmax"] == 2);
  // The depfile put the maps and the manifest under the edge.
  const std::string deps = run_ninja({"-t", "deps", "baked/studio.radiance.json"}).out;
  CHECK_THAT(deps, Catch::Contains("scene.json") && Catch::Contains("../../data/sample/studio.exr") &&
                       Catch::Contains("maps/sky.exr"));

  // 2. Nothing changed: Ninja has no work.
  CHECK_THAT(run_ninja({}).out, Catch::Contains("no work to do"));

  // 3. New content in the sky map: the bake reruns (Ninja explains why), rebakes only the
  // sky (its records say the rest is current), and restat imports only the sky's files.
  const auto before = mtimes(ex / "baked");
  write_sky((ex / "maps/sky.exr").string(), 3.0);
  fs::last_write_time(ex / "maps/sky.exr", fs::file_time_type::clock::now());
  const t::RunResult r = run_ninja({"-d", "explain"});
  CHECK(steps(r.out) == std::vector<std::string>{"BAKE scene.json", "IMPORT game/sky.radiance.json",
                                                 "IMPORT game/sky.unity.json"});
  CHECK_THAT(r.out + r.err, Catch::Contains("maps/sky.exr"));
  const auto after = mtimes(ex / "baked");
  for (const auto& [file, time] : before) {
    INFO(file);
    CHECK((after.at(file) != time) == (file.rfind("sky.", 0) == 0));
  }
  CHECK_THAT(run_ninja({}).out, Catch::Contains("no work to do"));

  // Touched without new content: the bake runs, finds everything up to date, writes
  // nothing, and no import runs.
  fs::last_write_time(ex / "../../data/sample/studio.exr", fs::file_time_type::clock::now());
  CHECK(steps(run_ninja({}).out) == std::vector<std::string>{"BAKE scene.json"});
  CHECK(mtimes(ex / "baked") == after);
  CHECK_THAT(run_ninja({}).out, Catch::Contains("no work to do"));
}

TEST_CASE("examples/cmake: configured and built by CMake, then up to date", "[cli][bake][cmake]") {
  const auto cmake = t::find_tool("cmake", "cmake");
  const auto ninja = t::find_tool("ninja", "ninja-build");
  if (!cmake || !ninja) return;
  t::TempDir dir;
  const fs::path ex = copy_example(dir, "cmake");
  const fs::path build = dir.path() / "build";
  t::RunResult r = t::run_program(*cmake, {"-S", ex.string(), "-B", build.string(), "-G", "Ninja",
                                           "-DCMAKE_MAKE_PROGRAM=" + *ninja, "-DSHBAKE=" + t::shbake_exe()});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  r = t::run_program(*cmake, {"--build", build.string()});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Baking the scene with shbake"));
  for (const char* f : {"studio.radiance.json", "sky.three.json", "floor.brdf.exr", "floor.brdf.json"}) {
    CHECK(fs::exists(build / "baked" / f));
  }
  SHBAKE_CHECK_SCHEMA(t::read_bytes((build / "baked/studio.irradiance.json").string()), "irradiance.schema.json");
  r = t::run_program(*cmake, {"--build", build.string()});
  CHECK_THAT(r.out, Catch::Contains("no work to do"));
  // A new sky: CMake reruns the bake through the depfile.
  write_sky((ex / "maps/sky.exr").string(), 2.0);
  fs::last_write_time(ex / "maps/sky.exr", fs::file_time_type::clock::now());
  r = t::run_program(*cmake, {"--build", build.string()});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Baking the scene with shbake"));
}

}  // namespace t_cli_bake_examples_test
