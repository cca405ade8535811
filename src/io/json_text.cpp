// SPDX-License-Identifier: MIT
#include "io/json_text.h"

namespace shbake::io {
namespace {

bool is_flat_array(const Json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const Json& e : v) {
    if (e.is_structured()) return false;
  }
  return true;
}

void write(const Json& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  const std::string inner(static_cast<std::size_t>(indent + 1) * 2, ' ');
  if (v.is_object() && !v.empty()) {
    out += "{\n";
    bool first = true;
    for (const auto& [key, value] : v.items()) {
      if (!first) out += ",\n";
      first = false;
      out += inner;
      out += Json(key).dump();
      out += ": ";
      write(value, indent + 1, out);
    }
    out += "\n" + pad + "}";
  } else if (is_flat_array(v)) {
    out += '[';
    bool first = true;
    for (const Json& e : v) {
      if (!first) out += ", ";
      first = false;
      out += e.dump();
    }
    out += ']';
  } else if (v.is_array() && !v.empty()) {
    out += "[\n";
    bool first = true;
    for (const Json& e : v) {
      if (!first) out += ",\n";
      first = false;
      out += inner;
      write(e, indent + 1, out);
    }
    out += "\n" + pad + "]";
  } else {
    out += v.dump();
  }
}

}  // namespace

std::string to_json_text(const Json& value) {
  std::string out;
  write(value, 0, out);
  out += '\n';
  return out;
}

}  // namespace shbake::io
