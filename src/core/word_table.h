// SPDX-License-Identifier: MIT
// A word table: the names of an enum's values, in the order help texts, messages and the
// formats list them. Each enum has one, held by the layer that owns the enum; the CLI's
// choices, the manifest planning and the writers and readers of records all read it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shbake {

template <class T>
using WordTable = std::vector<std::pair<std::string, T>>;

/// The word of `value` in `table`; empty when the table has none.
template <class T>
const std::string& word_of(const WordTable<T>& table, T value) noexcept {
  static const std::string none;
  for (const auto& [word, v] : table) {
    if (v == value) return word;
  }
  return none;
}

/// The table's words for a message: "a", "a or b", "a, b or c" (`last` joins the last two).
template <class T>
std::string word_list(const WordTable<T>& table, std::string_view last = "or") {
  std::string out;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i + 1 == table.size() && i > 0) {
      out += ' ';
      out += last;
      out += ' ';
    } else if (i > 0) {
      out += ", ";
    }
    out += table[i].first;
  }
  return out;
}

/// The value `word` names in `table`, if any.
template <class T>
std::optional<T> value_of(const WordTable<T>& table, std::string_view word) {
  for (const auto& [w, v] : table) {
    if (w == word) return v;
  }
  return std::nullopt;
}

}  // namespace shbake
