// SPDX-License-Identifier: MIT
// Depfile escaping and formatting against strings derived by hand from the rules of GNU
// Make 4.3 and Ninja 1.11's depfile parser (see io/depfile.h). The real tools read these
// strings back in tests/cli/build_cli_test.cpp.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "core/error.h"
#include "io/depfile.h"

namespace t_unit_io_depfile_test {

using shbake::io::escape_depfile_path;
using shbake::io::format_depfile;

namespace {

bool is_usage_error(const shbake::Error& e) {
  return e.kind() == shbake::ErrorKind::invalid_argument;
}

}  // namespace

TEST_CASE("depfile paths of plain characters are written as they are", "[io][depfile]") {
  for (const std::string p : {"sky.exr", "maps/sub-dir/a_b+c,d.hdr", "./x~y/(1){2}@!].exr",
                              "a\\b.exr", "\xc3\xa9t\xc3\xa9.exr" /* été.exr in UTF-8 */}) {
    INFO(p);
    CHECK(escape_depfile_path(p) == p);
  }
}

TEST_CASE("depfile escaping of space, hash, colon and dollar", "[io][depfile]") {
  CHECK(escape_depfile_path("a b") == "a\\ b");
  CHECK(escape_depfile_path("a  b") == "a\\ \\ b");
  CHECK(escape_depfile_path(" lead") == "\\ lead");
  CHECK(escape_depfile_path("a#b") == "a\\#b");
  CHECK(escape_depfile_path("C:/maps/x.exr") == "C\\:/maps/x.exr");
  CHECK(escape_depfile_path("a$b") == "a$$b");
  CHECK(escape_depfile_path("$$") == "$$$$");
  // The acceptance case: a space, '$', '#' and ':' in one name.
  CHECK(escape_depfile_path("my map $x#y:z.exr") == "my\\ map\\ $$x\\#y\\:z.exr");
}

TEST_CASE("backslashes before a space are doubled, then one more escapes the space",
          "[io][depfile]") {
  // n backslashes + space in the name -> 2n+1 backslashes + space, which both Make and
  // Ninja read back as n backslashes and a space.
  CHECK(escape_depfile_path("a\\ b") == "a\\\\\\ b");        // n = 1: 3 backslashes
  CHECK(escape_depfile_path("a\\\\ b") == "a\\\\\\\\\\ b");  // n = 2: 5 backslashes
  CHECK(escape_depfile_path("a\\\\b") == "a\\\\b");          // not before a space: as is
}

TEST_CASE("depfile paths that Make or Ninja cannot read back are refused", "[io][depfile]") {
  const std::vector<std::string> refused{
      "",           "a\nb",     "a\rb",    "a\tb",   std::string("a\x01") + "b", "a\x7f",
      "a\"b",       "a&b",      "a'b",     "a*b",    "a;b",   "a<b",   "a>b",   "a?b",
      "a`b",        "a|b",      "a^b",     "a=b",    "a%b",   "a[1]",  "~/x",   "x:",
      "lib(m.o)",   "a\\#b",    "a\\:b",   "a\\$b",  "a\\"};
  for (const std::string& p : refused) {
    INFO("path: " << p);
    CHECK_THROWS_MATCHES(escape_depfile_path(p), shbake::Error,
                         Catch::Predicate<shbake::Error>(is_usage_error));
  }
}

TEST_CASE("a refused path is named on one line with the reason", "[io][depfile]") {
  CHECK_THROWS_WITH(escape_depfile_path("two\nlines.exr"),
                    "'two\\nlines.exr': cannot be written to a depfile: control characters "
                    "(newline, tab, ...) have no escape in Make or Ninja");
  CHECK_THROWS_WITH(escape_depfile_path("a=b.json"), Catch::StartsWith("'a=b.json': ") &&
                                                         Catch::Contains("'='"));
  CHECK_THROWS_WITH(escape_depfile_path("a&b"), Catch::Contains("'&'") && Catch::Contains("Ninja"));
}

TEST_CASE("format_depfile: targets, each prerequisite once, then empty rules", "[io][depfile]") {
  const std::vector<std::string> targets{"out.json", "out.bin"};
  const std::vector<std::string> prereqs{"in 1.exr", "cfg.ocio", "in 1.exr", "out.json"};
  CHECK(format_depfile(targets, prereqs) ==
        "out.json out.bin: \\\n"
        "  in\\ 1.exr \\\n"
        "  cfg.ocio\n"
        "in\\ 1.exr:\n"
        "cfg.ocio:\n");
  const std::vector<std::string> one{"a b.json"};
  CHECK(format_depfile(one, {}) == "a\\ b.json:\n");
}

TEST_CASE("format_depfile refuses no targets and unrepresentable paths", "[io][depfile]") {
  const std::vector<std::string> none;
  const std::vector<std::string> in{"x.exr"};
  CHECK_THROWS_MATCHES(format_depfile(none, in), shbake::Error,
                       Catch::Predicate<shbake::Error>(is_usage_error));
  const std::vector<std::string> out{"o.json"};
  const std::vector<std::string> bad{"x.exr", "y;z.exr"};
  CHECK_THROWS_WITH(format_depfile(out, bad), Catch::Contains("y;z.exr"));
}

}  // namespace t_unit_io_depfile_test
