// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "core/text.h"

namespace t_unit_core_text_test {

using shbake::printable;
using shbake::range_text;

TEST_CASE("printable keeps plain text and valid UTF-8 as it is", "[core][text]") {
  CHECK(printable("sky.exr: reading header") == "sky.exr: reading header");
  CHECK(printable("") == "");
  CHECK(printable("C:\\maps\\sky.exr") == "C:\\maps\\sky.exr");  // backslashes are not doubled
  // e-acute (2 bytes), the euro sign (3), U+10348 (4), U+00A0 (the first code point after C1)
  const std::string utf8 = "caf\xc3\xa9 \xe2\x82\xac \xf0\x90\x8d\x88 \xc2\xa0";
  CHECK(printable(utf8) == utf8);
}

TEST_CASE("printable makes line breaks and control characters visible", "[core][text]") {
  CHECK(printable("R\nshbake project: note: forged") == "R\\nshbake project: note: forged");
  CHECK(printable(std::string("a\0b", 3)) == "a\\x00b");
  CHECK(printable("\r\t\x1b[31m\x7f") == "\\x0d\\x09\\x1b[31m\\x7f");
  CHECK(printable("\x1f") == "\\x1f");
}

TEST_CASE("printable escapes C1 controls and bytes that are not UTF-8", "[core][text]") {
  CHECK(printable("\xc2\x9b" "2J") == "\\xc2\\x9b2J");  // U+009B, the 8-bit CSI
  CHECK(printable("\xc2\x80") == "\\xc2\\x80");
  CHECK(printable("\xff\xfe") == "\\xff\\xfe");
  CHECK(printable("\xc3") == "\\xc3");                   // a sequence cut short at the end
  CHECK(printable("\xc3(") == "\\xc3(");                 // a lead byte without its continuation
  CHECK(printable("\xc0\xaf") == "\\xc0\\xaf");          // overlong '/'
  CHECK(printable("\xed\xa0\x80") == "\\xed\\xa0\\x80"); // a UTF-16 surrogate
  CHECK(printable("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
}

TEST_CASE("range_text writes each kind of end", "[core][text]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(range_text(0.001, 1, false, false) == "0.001 to 1");
  CHECK(range_text(0, 1, true, true) == "(0, 1)");
  CHECK(range_text(0, 90, true, false) == "(0, 90]");
  CHECK(range_text(1, 2, false, true) == "[1, 2)");
  CHECK(range_text(0, inf, true, true) == "> 0");
  CHECK(range_text(0, inf, false, true) == ">= 0");
  CHECK(range_text(1e-12, 1.5, false, false) == "1e-12 to 1.5");
}

}  // namespace t_unit_core_text_test
