// SPDX-License-Identifier: MIT
// `shbake completion`: each script is valid for its shell (bash -n, zsh -n, fish -n), names
// every subcommand and every long option that --help prints (parsed here from --help, not
// from the generator's walk), and completes as expected when the real shells run it.
#include <catch2/catch.hpp>

#include <regex>
#include <set>
#include <sstream>

#include "cli/exit_codes.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_cli_completion_cli_test {

namespace t = shbake::test;

namespace {

std::string script(const std::string& shell) {
  const t::RunResult r = t::run_shbake({"completion", shell});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.err.empty());
  return r.out;
}

std::vector<std::string> subcommands() {
  const t::RunResult r = t::run_shbake({"--help"});
  REQUIRE(r.exit_code == 0);
  std::vector<std::string> names;
  std::istringstream in(r.out.substr(r.out.find("Subcommands:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line) && line.size() > 2 && line[0] == ' ') {
    std::istringstream words(line);
    std::string name;
    words >> name;
    names.push_back(name);
  }
  REQUIRE(names.size() >= 5);
  return names;
}

// The long options of a --help text, as docs_test.cpp reads them.
std::set<std::string> long_options(const std::vector<std::string>& args) {
  const t::RunResult r = t::run_shbake(args);
  REQUIRE(r.exit_code == 0);
  std::set<std::string> found;
  const std::regex re("--[a-z][a-z0-9-]*");
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), re); it != std::sregex_iterator(); ++it) {
    found.insert(it->str());
  }
  return found;
}

// The completions bash offers for the words of a command line (the last is being typed).
std::vector<std::string> bash_complete(const std::string& script_path, const std::string& cwd,
                                       const std::vector<std::string>& words) {
  std::string array;
  for (const auto& w : words) array += " '" + w + "'";
  const std::string program = "cd '" + cwd + "' && source '" + script_path + "' && COMP_WORDS=(" + array +
                              ") && COMP_CWORD=$((${#COMP_WORDS[@]} - 1)) && _shbake && "
                              "printf '%s\\n' \"${COMPREPLY[@]}\"";
  const t::RunResult r = t::run_program("/bin/bash", {"--norc", "-c", program});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::vector<std::string> out;
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty()) out.push_back(line);
  }
  std::sort(out.begin(), out.end());
  return out;
}

using Words = std::vector<std::string>;

}  // namespace

TEST_CASE("completion scripts name every subcommand and every long option of --help",
          "[cli][completion]") {
  // What every script must name: each command, and the long options of each --help.
  std::vector<std::pair<std::string, std::set<std::string>>> expected{{"", long_options({"--help"})}};
  for (const auto& c : subcommands()) expected.emplace_back(c, long_options({c, "--help"}));
  for (const std::string shell : {"bash", "zsh", "fish"}) {
    const std::string text = script(shell);
    INFO(shell);
    // fish spells a long option "-l name"; bash and zsh write "--name".
    const auto spelled = [&](const std::string& opt) {
      return shell == "fish" ? "-l " + opt.substr(2) + " " : opt;
    };
    for (const auto& [command, options] : expected) {
      INFO("command " << command);
      CHECK(text.find(command) != std::string::npos);
      for (const auto& opt : options) {
        INFO(opt);
        CHECK(text.find(spelled(opt)) != std::string::npos);
      }
    }
  }
}

TEST_CASE("completion refuses a shell it does not know", "[cli][completion]") {
  CHECK(t::run_shbake({"completion", "tcsh"}).exit_code == static_cast<int>(shbake::cli::ExitCode::usage));
  CHECK(t::run_shbake({"completion"}).exit_code == static_cast<int>(shbake::cli::ExitCode::usage));
}

TEST_CASE("the bash script is valid bash and completes commands, options, words and files",
          "[cli][completion][bash]") {
  t::TempDir dir;
  const std::string path = dir.file("shbake.bash");
  t::write_bytes(path, script("bash"));
  const t::RunResult syntax = t::run_program("/bin/bash", {"-n", path});
  INFO(syntax.err);
  CHECK(syntax.exit_code == 0);
  const std::string cwd = dir.file("work");
  std::filesystem::create_directory(cwd);
  for (const char* f : {"sky one.exr", "sky2.hdr", "other.txt"}) t::write_bytes(cwd + "/" + f, "");

  CHECK(bash_complete(path, cwd, {"shbake", "rot"}) == Words{"rotate", "rotation-table"});
  CHECK(bash_complete(path, cwd, {"shbake", "--v"}) == Words{"--verbose", "--version"});
  CHECK(bash_complete(path, cwd, {"shbake", "project", "--la"}) == Words{"--layer", "--layout"});
  // Global options after the command, where the parser accepts them too.
  CHECK(bash_complete(path, cwd, {"shbake", "project", "--pro"}) == Words{"--progress"});
  CHECK(bash_complete(path, cwd, {"shbake", "bake", "--progress", "al"}) == Words{"always"});
  CHECK(bash_complete(path, cwd, {"shbake", "info", "--qu"}) == Words{"--quiet"});
  CHECK(bash_complete(path, cwd, {"shbake", "project", "--layout", "cross"}) == Words{"cross-h", "cross-v"});
  CHECK(bash_complete(path, cwd, {"shbake", "project", "--layout", "=", "s"}) == Words{"strip-h", "strip-v"});
  CHECK(bash_complete(path, cwd, {"shbake", "-q", "project", "sky"}) == Words{"sky one.exr", "sky2.hdr"});
  CHECK(bash_complete(path, cwd, {"shbake", "project", "x.exr", "--depfile", "o"}) == Words{"other.txt"});
  CHECK(bash_complete(path, cwd, {"shbake", "project", "--lmax", ""}).empty());  // a number
  CHECK(bash_complete(path, cwd, {"shbake", "rotation-table", "--kind", ""}) ==
        Words{"frames", "matrices", "x90"});
  CHECK(bash_complete(path, cwd, {"shbake", "completion", ""}) == Words{"bash", "fish", "zsh"});
}

TEST_CASE("the zsh script is valid zsh and completes in a real zsh", "[cli][completion][zsh]") {
  const auto zsh = t::find_tool("zsh", "zsh");
  if (!zsh) return;
  t::TempDir dir;
  t::write_bytes(dir.file("_shbake"), script("zsh"));
  const t::RunResult syntax = t::run_program(*zsh, {"-n", dir.file("_shbake")});
  INFO(syntax.err);
  CHECK(syntax.exit_code == 0);
  // For each case a fresh interactive zsh on a pseudo-terminal (zsh/zpty) with the script in
  // $fpath: type a line and TAB, and wait until the completed text appears. `timeout` ends
  // a run that never sees it; the checks below then fail.
  const std::string driver = R"(zmodload zsh/zpty
try() {
  zpty z 'zsh -f -i'
  zpty -w z 'PS1="RE""ADY> "; fpath=()" + dir.path().string() + R"( $fpath); autoload -U compinit; compinit -u -D'
  zpty -r z out '*READY> *'
  zpty -n -w z "$1"$'\t'
  zpty -r z out "*$2*" && print -r -- "OK $2"
  zpty -d z
}
try 'shbake proj' 'project'
try 'shbake project --layout=mirr' 'mirrorball'
try 'shbake project --cube-con' 'cube-convention'
try 'shbake rotation-table --kind ma' 'matrices'
try 'shbake completion fi' 'fish'
)";
  t::write_bytes(dir.file("driver.zsh"), driver);
  const t::RunResult r = t::run_program("/usr/bin/timeout", {"30", *zsh, "-f", dir.file("driver.zsh")});
  INFO(r.out << r.err);
  for (const char* expected : {"OK project", "OK mirrorball", "OK cube-convention", "OK matrices", "OK fish"}) {
    CHECK(r.out.find(expected) != std::string::npos);
  }
}

TEST_CASE("the fish script is valid fish and completes in a real fish", "[cli][completion][fish]") {
  const auto fish = t::find_tool("fish", "fish");
  if (!fish) return;
  t::TempDir dir;
  const std::string path = dir.file("shbake.fish");
  t::write_bytes(path, script("fish"));
  const t::RunResult syntax = t::run_program(*fish, {"--no-config", "-n", path});
  INFO(syntax.err);
  CHECK(syntax.exit_code == 0);
  t::write_bytes(dir.file("sky.exr"), "");
  // `complete -C LINE` prints fish's completions of LINE, one per line (word TAB description).
  const auto complete = [&](const std::string& line) {
    const t::RunResult r = t::run_program(
        *fish, {"--no-config", "-c", "cd '" + dir.path().string() + "'; source '" + path +
                                         "'; complete -C'" + line + "'"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    std::vector<std::string> words;
    std::istringstream lines(r.out);
    std::string l;
    while (std::getline(lines, l)) words.push_back(l.substr(0, l.find('\t')));
    std::sort(words.begin(), words.end());
    return words;
  };
  CHECK(complete("shbake rot") == Words{"rotate", "rotation-table"});
  CHECK(complete("shbake project --layout=cross") == Words{"--layout=cross-h", "--layout=cross-v"});
  CHECK(complete("shbake project --cube-convention ") == Words{"gl", "openexr"});
  CHECK(complete("shbake project sk") == Words{"sky.exr"});
  CHECK(complete("shbake project --lmax ").empty());
  CHECK(complete("shbake completion ") == Words{"bash", "fish", "zsh"});
}

}  // namespace t_cli_completion_cli_test
