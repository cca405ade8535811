// SPDX-License-Identifier: MIT
#include "io/depfile.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/error.h"

namespace shbake::io {
namespace {

// The path on one line for the error message: control characters as \n, \t, \xNN.
std::string printable(std::string_view path) {
  std::string out;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

[[noreturn]] void refuse(std::string_view path, const std::string& why) {
  throw Error(ErrorKind::invalid_argument,
              "'" + printable(path) + "': cannot be written to a depfile: " + why);
}

bool is_plain(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x80) return true;
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  return std::string_view("+,/_.~(){}@!]-").find(c) != std::string_view::npos;
}

}  // namespace

std::string escape_depfile_path(std::string_view path) {
  if (path.empty()) refuse(path, "the path is empty");
  if (path.front() == '~') refuse(path, "a leading '~' is Make's home-directory expansion");
  if (path.back() == ':') refuse(path, "Ninja cannot read a name that ends with ':'");
  if (path.back() == ')' && path.find('(') != std::string_view::npos) {
    refuse(path, "Make reads a name ending in '(...)' as an archive member");
  }
  std::string out;
  std::size_t backslashes = 0;  // the run of backslashes just before the current character
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      refuse(path, "control characters (newline, tab, ...) have no escape in Make or Ninja");
    }
    if (c == '\\') {
      out += c;
      ++backslashes;
      continue;
    }
    if (backslashes > 0 && (c == '#' || c == ':' || c == '$')) {
      refuse(path, std::string("Make and Ninja read a backslash before '") + c + "' differently");
    }
    if (c == ' ') {
      out.append(backslashes + 1, '\\');  // 2n+1 backslashes in all
      out += ' ';
    } else if (c == '#' || c == ':') {
      out += '\\';
      out += c;
    } else if (c == '$') {
      out += "$$";
    } else if (c == '=' || c == '%' || c == '[') {
      refuse(path, std::string("'") + c + "' is special to Make (" +
                       (c == '=' ? "a variable assignment" : c == '%' ? "a pattern" : "a wildcard") +
                       ") and cannot be escaped for both Make and Ninja");
    } else if (!is_plain(c)) {
      refuse(path, std::string("Ninja's depfile parser has no escape for '") + c + "'");
    } else {
      out += c;
    }
    backslashes = 0;
  }
  if (backslashes > 0) refuse(path, "Make and Ninja read a trailing backslash differently");
  return out;
}

std::string format_depfile(std::span<const std::string> targets,
                           std::span<const std::string> prerequisites) {
  if (targets.empty()) {
    throw Error(ErrorKind::invalid_argument, "a depfile needs at least one output file");
  }
  std::string text;
  for (const std::string& t : targets) {
    if (!text.empty()) text += ' ';
    text += escape_depfile_path(t);
  }
  text += ':';
  std::vector<std::string> seen;
  for (const std::string& p : prerequisites) {
    const std::string escaped = escape_depfile_path(p);
    if (std::find(targets.begin(), targets.end(), p) != targets.end()) continue;
    if (std::find(seen.begin(), seen.end(), escaped) != seen.end()) continue;
    seen.push_back(escaped);
    text += " \\\n  " + escaped;
  }
  text += '\n';
  for (const std::string& p : seen) text += p + ":\n";
  return text;
}

}  // namespace shbake::io
