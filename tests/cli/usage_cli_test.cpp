// SPDX-License-Identifier: MIT
// Command-line manners through the real binary: unknown options and commands are named with
// the nearest known one, global flags are accepted before or after the command, a bare
// `shbake` shows the help, and numeric option values are refused with the value as given
// and the real range.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace t_cli_usage_cli_test {

using shbake::cli::ExitCode;
namespace t = shbake::test;

namespace {

constexpr int kUsage = static_cast<int>(ExitCode::usage);

// A uniform 16 x 8 lat-long map.
std::string small_map(const t::TempDir& dir) {
  const std::string path = dir.file("map.exr");
  t::write_image(path, 16, 8, std::vector<float>(16 * 8 * 3, 1.0f));
  return path;
}

}  // namespace

TEST_CASE("an unknown option is named, with the nearest option of that command", "[cli][usage]") {
  t::TempDir dir;
  const std::string map = small_map(dir);
  struct Case {
    std::vector<std::string> args;
    std::string message;  // the whole error line
  };
  const std::vector<Case> cases{
      // The 4 is taken for a second input: the unknown option is still what is reported.
      {{"project", map, "--lmx", "4", "-o", "-"}, "shbake project: error: unknown option --lmx; did you mean --lmax?"},
      {{"project", map, "-o", "-", "--lmx=4"}, "shbake project: error: unknown option --lmx; did you mean --lmax?"},
      {{"project", map, "-o", "-", "--thread", "2"}, "shbake project: error: unknown option --thread; did you mean --threads?"},
      {{"project", map, "-o", "-", "-lmax", "4"}, "shbake project: error: unknown option -lmax; did you mean --lmax?"},
      {{"project", map, "-O", "-"}, "shbake project: error: unknown option -O; did you mean -o?"},
      {{"bake", "scene.json", "--dryrun"}, "shbake bake: error: unknown option --dryrun; did you mean --dry-run?"},
      {{"project", map, "-o", "-", "--frobnicate"}, "shbake project: error: unknown option --frobnicate"},
      // An option of another command: the nearest of this one's, or none.
      {{"rotate", "c.json", "-o", "-", "--lmax", "2"}, "shbake rotate: error: unknown option --lmax"},
      // A global option given before the command is still reported for that command.
      {{"--quite", "project", map, "-o", "-"}, "shbake project: error: unknown option --quite; did you mean --quiet?"},
      {{"--quite"}, "shbake: error: unknown option --quite; did you mean --quiet?"},
  };
  for (const Case& c : cases) {
    const t::RunResult r = t::run_shbake(c.args);
    INFO(c.args[0] << " ... " << r.err);
    CHECK(r.exit_code == kUsage);
    CHECK(r.err.substr(0, r.err.find('\n')) == c.message);
    CHECK(r.out.empty());
  }
}

TEST_CASE("an unknown command is named, with the nearest command", "[cli][usage]") {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"projcet", "shbake: error: unknown command 'projcet'; did you mean 'project'?"},
      {"irradience", "shbake: error: unknown command 'irradience'; did you mean 'irradiance'?"},
      {"rotation_table", "shbake: error: unknown command 'rotation_table'; did you mean 'rotation-table'?"},
      {"convert", "shbake: error: unknown command 'convert'"},
  };
  for (const auto& [word, message] : cases) {
    const t::RunResult r = t::run_shbake({word, "map.exr", "-o", "out.json"});
    INFO(r.err);
    CHECK(r.exit_code == kUsage);
    CHECK(r.err.substr(0, r.err.find('\n')) == message);
    CHECK_THAT(r.err, Catch::Contains("See 'shbake --help'."));
  }
}

TEST_CASE("bare shbake prints the help on stderr and exits 1, as ktx does", "[cli][usage]") {
  for (const std::vector<std::string>& args : {std::vector<std::string>{}, std::vector<std::string>{"-q"}}) {
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == kUsage);
    CHECK(r.out.empty());  // standard output carries only data
    CHECK(r.err.rfind("shbake: error: no command given\n", 0) == 0);
    // The same help as --help, with every command listed.
    const t::RunResult help = t::run_shbake({"--help"});
    CHECK(r.err.find(help.out) != std::string::npos);
    for (const char* command : {"project", "irradiance", "bake", "preview"}) CHECK_THAT(r.err, Catch::Contains(command));
  }
}

TEST_CASE("global flags are accepted before or after the command", "[cli][usage]") {
  t::TempDir dir;
  std::vector<float> texels(16 * 8 * 3, 1.0f);
  texels[4] = -1.0f;  // one negative value: a warning that -q silences
  const std::string map = dir.file("neg.exr");
  t::write_image(map, 16, 8, texels);
  const t::RunResult plain = t::run_shbake({"project", map, "-o", dir.file("a.json")});
  REQUIRE(plain.exit_code == 0);
  REQUIRE_THAT(plain.err, Catch::Contains("warning: "));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"-q", "project", map, "-o", dir.file("b.json")},
        std::vector<std::string>{"project", "-q", map, "-o", dir.file("b.json")},
        std::vector<std::string>{"project", map, "-o", dir.file("b.json"), "--quiet"}}) {
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    CHECK(t::read_bytes(dir.file("b.json")) == t::read_bytes(dir.file("a.json")));
  }
  const t::RunResult verbose = t::run_shbake({"project", map, "-o", dir.file("c.json"), "-v"});
  CHECK(verbose.exit_code == 0);
  CHECK_THAT(verbose.err, Catch::Contains("note: wrote " + dir.file("c.json")));
  // --progress always (stderr is not a terminal here: a line per item start and end).
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--progress", "always", "project", map, "-o", "-"},
        std::vector<std::string>{"project", map, "-o", "-", "--progress", "always"}}) {
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.err, Catch::Contains("shbake project: [1/1] " + map + ": done"));
  }
  // -q and -v still exclude each other, wherever they are.
  const t::RunResult both = t::run_shbake({"-q", "project", map, "-o", "-", "-v"});
  CHECK(both.exit_code == kUsage);
  CHECK_THAT(both.err, Catch::Contains("excludes"));
}

TEST_CASE("numeric option values are refused with the value as given and the real range", "[cli][usage]") {
  t::TempDir dir;
  const std::string map = small_map(dir);
  struct Case {
    std::string command;
    std::vector<std::string> extra;
    std::string message;
  };
  const std::vector<Case> cases{
      {"project", {"--threads", "-1"}, "--threads: -1 is out of range (expected 0..1024)"},
      {"project", {"--threads", "1025"}, "--threads: 1025 is out of range (expected 0..1024)"},
      {"project", {"--threads", "two"}, "--threads: 'two' is not an integer (expected 0..1024)"},
      {"project", {"--max-pixels", "9223372036854775808"},
       "--max-pixels: 9223372036854775808 is out of range (expected 1..9223372036854775807)"},
      {"project", {"--max-pixels", "0"}, "--max-pixels: 0 is out of range (expected 1..9223372036854775807)"},
      {"project", {"--lmax", "0x10"}, "--lmax: '0x10' is not an integer (expected 0..2800)"},
      {"project", {"--lmax", "1e3"}, "--lmax: '1e3' is not an integer (expected 0..2800)"},
      {"project", {"--subimage", "-1"}, "--subimage: -1 is out of range (expected 0..2147483647)"},
      {"irradiance", {"--window-width", "0"}, "--window-width: 0 is out of range (expected > 0)"},
      {"irradiance", {"--window-strength", "-1"}, "--window-strength: -1 is out of range (expected >= 0)"},
      {"irradiance", {"--sun-min-flux", "2"}, "--sun-min-flux: 2 is out of range (expected 0 to 1)"},
      {"irradiance", {"--sun-threshold", "nan"}, "--sun-threshold: 'nan' is not a finite number (expected > 0)"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{c.command, map, "-o", dir.file("out.json")};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == kUsage);
    CHECK(r.err.substr(0, r.err.find('\n')) == "shbake " + c.command + ": error: " + c.message);
  }
}

TEST_CASE("integer option values are read in base 10", "[cli][usage]") {
  // CLI11 alone reads 010 as octal 8 (strtoll with base 0); here leading zeros and a '+'
  // sign are those of a decimal number.
  t::TempDir dir;
  const std::string map = small_map(dir);
  for (const auto& [given, lmax] : std::vector<std::pair<std::string, int>>{{"010", 10}, {"+3", 3}, {"007", 7}}) {
    const t::RunResult r = t::run_shbake({"project", map, "-o", "-", "--lmax", given});
    INFO(given << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(r.out)["lmax"] == lmax);
  }
}

}  // namespace t_cli_usage_cli_test
