// SPDX-License-Identifier: MIT
// Nothing from an input is ever executed or given to a shell (issue 9, path safety): file
// names, manifest fields and option values full of shell syntax are used as the literal
// text they are, and shbake's sources contain no call that could start another program.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <regex>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_no_shell_cli_test {

namespace fs = std::filesystem;
namespace t = shbake::test;
using Json = nlohmann::json;

TEST_CASE("shbake's sources start no other program", "[cli][no-shell]") {
  // system(3), popen(3), the exec(3) family, posix_spawn(3), fork(2) and wordexp(3) (which
  // runs a shell for command substitution): none may appear in src/.
  const std::regex call(R"((^|[^A-Za-z0-9_.>])(system|popen|execl|execlp|execle|execv|execvp|execvpe|fexecve|posix_spawnp?|fork|vfork|wordexp)\s*\()");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(t::source_dir() + "/src")) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".cpp" && ext != ".h" && ext != ".in") continue;
    ++files;
    // Code only: comments may well say "build system (Make)".
    const std::string text = std::regex_replace(t::read_bytes(e.path().string()), std::regex("//[^\n]*"), "");
    std::smatch m;
    INFO(e.path().string());
    CHECK_FALSE(std::regex_search(text, m, call));
  }
  CHECK(files > 50);
}

namespace {

// Runs shbake in `dir`, where a shell running any of the strings would create "pwned".
t::RunResult run_in(const t::TempDir& dir, const std::vector<std::string>& args) {
  t::RunOptions options;
  options.cwd = dir.path().string();
  return t::run_shbake(args, options);
}

}  // namespace

TEST_CASE("shell syntax in file names, manifests and options is taken literally", "[cli][no-shell]") {
  t::TempDir dir;
  const std::string marker = dir.file("pwned");
  // Every way a shell would run `touch pwned` (in the folder shbake runs in) from a string.
  const std::vector<std::string> attacks{"$(touch pwned)", "`touch pwned`", "; touch pwned", "| touch pwned",
                                         "&& touch pwned"};
  std::vector<float> rgb(16 * 8 * 3, 1.0f);
  // A real map whose name is one of them: used as the name it is.
  const std::string odd = dir.file("sky $(touch pwned).exr");
  t::write_image(odd, 16, 8, rgb);
  const t::RunResult ok = run_in(dir, {"project", odd, "-o", "-"});
  INFO(ok.err);
  REQUIRE(ok.exit_code == 0);
  CHECK(Json::parse(ok.out)["source"]["path"] == "sky $(touch pwned).exr");

  for (const std::string& a : attacks) {
    INFO(a);
    // As a map path, an output path, a colour space, a layer, a rotation, an axes spec.
    CHECK(run_in(dir, {"project", a, "-o", "-"}).exit_code == static_cast<int>(shbake::cli::ExitCode::io));
    // An output named so is simply a file of that name.
    CHECK(run_in(dir, {"project", odd, "-o", dir.file("out " + a)}).exit_code == 0);
    CHECK(fs::is_regular_file(dir.file("out " + a)));
    CHECK(run_in(dir, {"project", odd, "-o", "-", "--input-colorspace", a}).exit_code ==
          static_cast<int>(shbake::cli::ExitCode::usage));
    CHECK(run_in(dir, {"project", odd, "-o", "-", "--layer", a}).exit_code != 0);
    CHECK(run_in(dir, {"project", odd, "-o", "-", "--rotation", a}).exit_code ==
          static_cast<int>(shbake::cli::ExitCode::usage));
    CHECK(run_in(dir, {"project", odd, "-o", "-", "--axes", a}).exit_code ==
          static_cast<int>(shbake::cli::ExitCode::usage));
    // In a manifest: paths, the colour space, the OCIO config, a layer.
    const Json m{{"format", "shbake.manifest"},
                 {"schema_version", 1},
                 {"output", "out"},
                 {"environments",
                  Json::array({Json{{"name", "a"}, {"path", a}},
                               Json{{"name", "b"}, {"path", fs::path(odd).filename().string()}, {"color_space", a},
                                    {"layer", a}}})}};
    t::write_bytes(dir.file("scene.json"), m.dump());
    CHECK(run_in(dir, {"bake", dir.file("scene.json")}).exit_code != 0);
    Json with_config = m;
    with_config["ocio_config"] = a;
    t::write_bytes(dir.file("scene.json"), with_config.dump());
    CHECK(run_in(dir, {"bake", dir.file("scene.json")}).exit_code != 0);
  }
  CHECK_FALSE(fs::exists(marker));
}

}  // namespace t_cli_no_shell_cli_test
