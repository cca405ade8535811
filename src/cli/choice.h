// SPDX-License-Identifier: MIT
// An option that takes one of a fixed set of words and stores the matching enum value.
// Help shows the words in the order given ("auto|latlong"), the first being the default
// unless the target already holds another listed value.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace shbake::cli {

template <class T>
CLI::Option* add_choice(CLI::App& app, const std::string& name, T& target,
                        std::vector<std::pair<std::string, T>> choices, const std::string& help) {
  std::string words;
  std::string current;
  for (const auto& [word, value] : choices) {
    words += (words.empty() ? "" : "|") + word;
    if (value == target && current.empty()) current = word;
  }
  CLI::Option* opt = app.add_option_function<std::string>(
      name,
      [&target, choices](const std::string& given) {
        for (const auto& [word, value] : choices) {
          if (word == given) target = value;
        }
      },
      help);
  opt->check(CLI::Validator(
      [choices, words](std::string& given) {
        for (const auto& c : choices) {
          if (c.first == given) return std::string();
        }
        return "'" + given + "' is not one of " + words;
      },
      ""));
  opt->type_name(words);
  opt->default_str(current);
  return opt;
}

}  // namespace shbake::cli
