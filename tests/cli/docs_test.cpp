// SPDX-License-Identifier: MIT
// The man pages stay in step with the command line: every option, long and short, that
// --help prints for the tool is documented in man/shbake.1 and for each subcommand in
// man/shbake-<command>.1, shbake.1 names every command, and its EXIT STATUS lists every
// code of src/cli/exit_codes.h, and every command's page the statuses of a stopped run.
#include <catch2/catch.hpp>

#include <regex>
#include <set>
#include <sstream>

#include "cli/exit_codes.h"
#include "cli/map_options.h"
#include "support/maps.h"
#include "support/run.h"

namespace t_cli_docs_test {

namespace t = shbake::test;

namespace {

std::string man_text(const std::string& page = "shbake") {
  std::string text = t::read_bytes(t::source_dir() + "/man/" + page + ".1");
  // roff writes a literal minus as \- ; compare in plain text.
  std::string plain;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == '-') continue;
    plain += text[i];
  }
  return plain;
}

std::set<std::string> long_options(const std::string& help) {
  std::set<std::string> found;
  const std::regex re("--[a-z][a-z0-9-]*");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), re); it != std::sregex_iterator(); ++it) {
    found.insert(it->str());
  }
  return found;
}

// Short options as CLI11 lists them: at the start of a help line, "  -o,--output ...".
std::set<std::string> short_options(const std::string& help) {
  std::set<std::string> found;
  const std::regex re("(^|\n) +(-[a-zA-Z])[, ]");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), re); it != std::sregex_iterator(); ++it) {
    found.insert((*it)[2].str());
  }
  return found;
}

// `opt` ("-o") appears in the page as an option of its own, not inside "-only" or "-x,-y".
bool documents_short(const std::string& page, const std::string& opt) {
  return std::regex_search(page, std::regex("(^|[^A-Za-z0-9-])" + opt + "([^A-Za-z0-9-]|$)"));
}

std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help.substr(help.find("Subcommands:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.size() < 3 || line[0] != ' ') break;
    std::istringstream words(line);
    std::string name;
    words >> name;
    names.push_back(name);
  }
  return names;
}

}  // namespace

TEST_CASE("every long option in --help is documented in the man pages", "[cli][docs]") {
  const std::string overview = man_text();
  const t::RunResult top = t::run_shbake({"--help"});
  REQUIRE(top.exit_code == 0);
  const std::vector<std::string> commands = subcommands(top.out);
  REQUIRE_FALSE(commands.empty());
  for (const auto& opt : long_options(top.out)) {
    INFO("shbake " << opt);
    CHECK(overview.find(opt) != std::string::npos);
  }
  REQUIRE(short_options(top.out).count("-q") == 1);  // the parser below sees short options
  for (const auto& opt : short_options(top.out)) {
    INFO("shbake " << opt);
    CHECK(documents_short(overview, opt));
  }
  for (const auto& c : commands) {
    INFO("subcommand " << c);
    CHECK(overview.find(".B shbake-" + c + " (1)") != std::string::npos);
    const t::RunResult r = t::run_shbake({c, "--help"});
    REQUIRE(r.exit_code == 0);
    const std::string page = man_text("shbake-" + c);
    for (const auto& opt : long_options(r.out)) {
      INFO(opt);
      CHECK(page.find(opt) != std::string::npos);
    }
    for (const auto& opt : short_options(r.out)) {
      INFO(opt);
      CHECK(documents_short(page, opt));
    }
  }
}

TEST_CASE("the man page's EXIT STATUS lists every exit code", "[cli][docs]") {
  const std::string man = man_text();
  const auto at = man.find(".SH \"EXIT STATUS\"");
  REQUIRE(at != std::string::npos);
  const std::string section = man.substr(at, man.find(".SH", at + 4) - at);
  for (const auto& info : shbake::cli::kExitCodes) {
    const std::string line = ".B " + std::to_string(static_cast<int>(info.code)) + "\n";
    INFO(info.name);
    CHECK(section.find(line) != std::string::npos);
    CHECK(section.find(std::string(info.name)) != std::string::npos);
  }
}

TEST_CASE("every command's man page gives the stop statuses of exit_codes.h with their signals",
          "[cli][docs][signals]") {
  // "129 (SIGHUP)" and so on: each status from 128 up with the signal its meaning names.
  std::vector<std::string> stops;
  for (const auto& info : shbake::cli::kExitCodes) {
    if (static_cast<int>(info.code) < 128) continue;
    std::smatch m;
    const std::string meaning(info.meaning);
    REQUIRE(std::regex_search(meaning, m, std::regex("SIG[A-Z]+")));
    stops.push_back(std::to_string(static_cast<int>(info.code)) + " (" + m.str());
  }
  REQUIRE(stops.size() == 4);
  const t::RunResult top = t::run_shbake({"--help"});
  REQUIRE(top.exit_code == 0);
  for (const auto& c : subcommands(top.out)) {
    const std::string page = man_text("shbake-" + c);
    const auto at = page.find(".SH \"EXIT STATUS\"");
    REQUIRE(at != std::string::npos);
    const std::string section = page.substr(at, page.find(".SH", at + 4) - at);
    for (const std::string& s : stops) {
      INFO("shbake-" << c << ".1: " << s);
      CHECK(section.find(s) != std::string::npos);
    }
  }
}

TEST_CASE("man shbake-bake names every quality the manifest accepts", "[cli][docs]") {
  // The words of project's --quality (the manifest's `quality` takes the same), from --help.
  const t::RunResult help = t::run_shbake({"project", "--help"});
  std::smatch m;
  REQUIRE(std::regex_search(help.out, m, std::regex("--quality ([a-z|]+)=")));
  const std::string words = m[1];
  const std::string page = man_text("shbake-bake");
  const auto at = page.find(".B Quality");
  REQUIRE(at != std::string::npos);
  std::smatch end;
  const std::string rest = page.substr(at);
  REQUIRE(std::regex_search(rest, end, std::regex("\n\\.(PP|SS|SH)")));
  const std::string paragraph = rest.substr(0, static_cast<std::size_t>(end.position(0)));
  INFO(paragraph);
  std::istringstream list(words);
  std::size_t count = 0;
  for (std::string word; std::getline(list, word, '|'); ++count) {
    INFO(word);
    CHECK(std::regex_search(paragraph, std::regex("\\n\\.BR? " + word + "( |,|;|\\n)")));
  }
  CHECK(count == 2);  // auto and reference (envmap/quality.h)
  CHECK(paragraph.find("only") == std::string::npos);
}

TEST_CASE("every man page that documents --threads states the range it accepts", "[cli][docs]") {
  const t::RunResult top = t::run_shbake({"--help"});
  for (const std::string& c : subcommands(top.out)) {
    const t::RunResult r = t::run_shbake({c, "--help"});
    if (r.out.find("--threads") == std::string::npos) continue;
    INFO(c);
    CHECK(r.out.find("INT:0.." + std::to_string(shbake::cli::kMaxThreads)) != std::string::npos);
    CHECK(man_text("shbake-" + c).find("Worker threads, 0 to " + std::to_string(shbake::cli::kMaxThreads)) !=
          std::string::npos);
  }
}

TEST_CASE("shbake --version prints the tool version", "[cli][docs]") {
  const t::RunResult r = t::run_shbake({"--version"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("shbake 0.") == 0);
}

}  // namespace t_cli_docs_test
