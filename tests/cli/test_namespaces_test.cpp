// SPDX-License-Identifier: MIT
// The test files' own namespaces (docs/hacking.md, "Tests"): the release and sanitizer
// builds compile tests/unit and tests/cli in unity batches (tests/CMakeLists.txt), where
// two files' helpers of the same name would collide, so every file wraps what follows its
// includes in `namespace t_PATH {` (PATH its path below tests/, without .cpp, every other
// character an underscore) and closes it on its last line. The expectation is that rule,
// derived from the path alone; a text that breaks it is shown to fail.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/run.h"

namespace t_cli_test_namespaces_test {

namespace fs = std::filesystem;
namespace t = shbake::test;

namespace {

// t_ and the path below tests/ without .cpp, other characters replaced by '_'.
std::string expected_namespace(const std::string& relative) {
  std::string id = "t_" + relative.substr(0, relative.size() - 4);
  for (char& c : id) {
    const bool word = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!word) c = '_';
  }
  return id;
}

// Empty when `text` opens `namespace ID {` after an #include (the includes stay outside;
// one inside a raw string further down is text) and closes it as its last line, else what
// is wrong.
std::string namespace_problem(const std::string& text, const std::string& id) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  bool included = false, opened = false;
  for (const std::string& line : lines) {
    if (line.rfind("#include", 0) == 0) included = true;
    if (line == "namespace " + id + " {") {
      if (!included) return "`namespace " + id + " {` comes before the includes";
      opened = true;
      break;
    }
  }
  if (!opened) return "no line `namespace " + id + " {`";
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty() || lines.back() != "}  // namespace " + id) return "the last line is not `}  // namespace " + id + "`";
  return "";
}

}  // namespace

TEST_CASE("every test file keeps its names in a namespace of its own", "[cli][unity]") {
  const fs::path tests = fs::path(t::source_dir()) / "tests";
  int files = 0;
  for (const char* folder : {"unit", "cli"}) {
    for (const auto& entry : fs::recursive_directory_iterator(tests / folder)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".cpp") continue;
      const std::string relative = fs::relative(entry.path(), tests).generic_string();
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      INFO(relative);
      CHECK(namespace_problem(text.str(), expected_namespace(relative)).empty());
      ++files;
    }
  }
  CHECK(files > 100);  // both folders were read
}

TEST_CASE("the namespace check refuses a file without its namespace", "[cli][unity]") {
  CHECK(expected_namespace("unit/sh/basis_test.cpp") == "t_unit_sh_basis_test");
  CHECK(expected_namespace("cli/a-b_test.cpp") == "t_cli_a_b_test");
  const std::string id = "t_unit_x_test";
  CHECK(namespace_problem("#include <a>\nnamespace t_unit_x_test {\nint f();\n}  // namespace t_unit_x_test\n", id).empty());
  CHECK(!namespace_problem("#include <a>\nnamespace {\nint f();\n}  // namespace\n", id).empty());
  CHECK(!namespace_problem("namespace t_unit_x_test {\n#include <a>\n}  // namespace t_unit_x_test\n", id).empty());
  CHECK(!namespace_problem("#include <a>\nnamespace t_unit_x_test {\nint f();\n}\nint g();\n", id).empty());
}

}  // namespace t_cli_test_namespaces_test
