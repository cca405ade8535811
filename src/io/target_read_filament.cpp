// SPDX-License-Identifier: MIT
// The Filament layout of io/target_read.h: cmgen's sh.txt, lines "(numbers); // label".
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "io/target_read_fields.h"

namespace shbake::io::target_fields {
namespace {

struct ShTxtLine {
  std::vector<double> numbers;
  std::string label;
  int line = 0;
};

std::vector<ShTxtLine> sh_txt_lines(std::string_view text, const std::string& name) {
  std::vector<ShTxtLine> out;
  int number = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++number;
    const std::string where = "sh.txt line " + std::to_string(number);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.empty()) continue;
    const std::size_t close = line.find(')');
    if (line.front() != '(' || close == std::string_view::npos || line.substr(close, 2) != ");") {
      bad(name, where + " is not \"(numbers); // label\"");
    }
    ShTxtLine parsed;
    parsed.line = number;
    std::string_view inner = line.substr(1, close - 1);
    while (true) {
      while (!inner.empty() && inner.front() == ' ') inner.remove_prefix(1);
      double x = 0.0;
      const auto [p, ec] = std::from_chars(inner.data(), inner.data() + inner.size(), x);
      if (ec != std::errc() || !std::isfinite(x)) bad(name, where + " holds something other than finite numbers");
      parsed.numbers.push_back(x);
      inner.remove_prefix(static_cast<std::size_t>(p - inner.data()));
      while (!inner.empty() && inner.front() == ' ') inner.remove_prefix(1);
      if (inner.empty()) break;
      if (inner.front() != ',') bad(name, where + " holds something other than comma-separated numbers");
      inner.remove_prefix(1);
    }
    std::string_view rest = line.substr(close + 2);
    while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    if (!rest.empty()) {
      if (rest.substr(0, 2) != "//") bad(name, where + " has text after ';' that is not a // comment");
      rest.remove_prefix(2);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      parsed.label = std::string(rest);
    }
    out.push_back(std::move(parsed));
  }
  return out;
}

}  // namespace

void read_filament(std::string_view text, const std::string& name, TargetFile& out) {
  const std::vector<ShTxtLine> lines = sh_txt_lines(text, name);
  if (lines.size() < 9) bad(name, "sh.txt holds " + std::to_string(lines.size()) + " lines; expected 9 (L00 .. L22)");
  for (int l = 0, i = 0; l <= 2; ++l) {
    for (int m = -l; m <= l; ++m, ++i) {
      const ShTxtLine& line = lines[static_cast<std::size_t>(i)];
      const std::string where = "sh.txt line " + std::to_string(line.line);
      const std::string coeff = "L" + std::to_string(l) + std::to_string(m);
      if (!line.label.empty()) {
        const std::string head = line.label.substr(0, line.label.find(','));
        if (head != coeff) bad(name, where + " is labelled '" + line.label + "'; expected " + coeff);
        if (line.label != coeff + ", irradiance, pre-scaled base") {
          unsupported(name, where + " is labelled '" + line.label + "': verify reads the pre-scaled irradiance (cmgen " +
                                "--sh-shader, '" + coeff + ", irradiance, pre-scaled base') that "
                                "IndirectLight::Builder::irradiance takes");
        }
      }
      if (line.numbers.size() != 3) bad(name, where + " must hold 3 numbers (r, g, b)");
      for (int ch = 0; ch < 3; ++ch) out.numbers(i, ch) = line.numbers[static_cast<std::size_t>(ch)];
    }
  }
  const std::size_t suns = lines.size() - 9;
  if (suns % 4 != 0) bad(name, "sh.txt: after the nine SH lines, each sun takes four lines; found " + std::to_string(suns));
  const char* parts[4] = {"direction", "color", "intensity", "sunAngularRadius"};
  const std::size_t sizes[4] = {3, 3, 1, 1};
  for (std::size_t s = 0; s < suns / 4; ++s) {
    std::array<const ShTxtLine*, 4> got{};
    for (std::size_t k = 0; k < 4; ++k) {
      const ShTxtLine& line = lines[9 + 4 * s + k];
      const std::string where = "sh.txt line " + std::to_string(line.line);
      if (line.label.find(parts[k]) == std::string::npos || line.numbers.size() != sizes[k]) {
        bad(name, where + " must be sun " + std::to_string(s) + "'s " + parts[k] + " (" + std::to_string(sizes[k]) +
                      " number(s))");
      }
      got[k] = &line;
    }
    const auto& d = got[0]->numbers;
    const Vec3 travel{d[0], d[1], d[2]};
    if (!(length(travel) > 0.0)) bad(name, "sh.txt line " + std::to_string(got[0]->line) + ": a zero direction");
    const auto& c = got[1]->numbers;
    out.lights.push_back(light_of(-1.0 * normalize(travel), {c[0], c[1], c[2]}, got[2]->numbers[0],
                                  got[3]->numbers[0] / kDegrees));
  }
}

}  // namespace shbake::io::target_fields
