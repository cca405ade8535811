// SPDX-License-Identifier: MIT
// An option that takes one of a fixed set of words and stores the matching enum value.
// Help shows the words in the order given ("auto|latlong"), the first being the default
// unless the target already holds another listed value. add_choice_list takes several.
// A retired word (one this version no longer takes) is refused with its own reason.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace shbake::cli {

/// A word an option no longer takes, and what its error says after "'word' ".
struct RetiredChoice {
  std::string word, reason;
};

namespace detail {

template <class T>
std::string choice_words(const std::vector<std::pair<std::string, T>>& choices) {
  std::string words;
  for (const auto& c : choices) words += (words.empty() ? "" : "|") + c.first;
  return words;
}

// Accepts exactly the words of `choices`; a retired word gets its own reason.
template <class T>
CLI::Validator choice_check(const std::vector<std::pair<std::string, T>>& choices,
                            const std::vector<RetiredChoice>& retired = {}) {
  return CLI::Validator(
      [choices, retired, words = choice_words(choices)](std::string& given) {
        for (const auto& c : choices) {
          if (c.first == given) return std::string();
        }
        for (const RetiredChoice& r : retired) {
          if (r.word == given) return "'" + given + "' " + r.reason;
        }
        return "'" + given + "' is not one of " + words;
      },
      "");
}

}  // namespace detail

template <class T>
CLI::Option* add_choice(CLI::App& app, const std::string& name, T& target,
                        std::vector<std::pair<std::string, T>> choices, const std::string& help,
                        const std::vector<RetiredChoice>& retired = {}) {
  std::string current;
  for (const auto& [word, value] : choices) {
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
  opt->check(detail::choice_check(choices, retired));
  opt->type_name(detail::choice_words(choices));
  opt->default_str(current);
  return opt;
}

/// A repeatable choice: each use takes one word or a comma-separated list of words
/// ("--target three,unity --target godot"); `values` gets each word's value once, in the
/// order first given (a word given twice counts once). Left empty when the option is not
/// given: the caller's default (shown as the first word) applies.
template <class T>
CLI::Option* add_choice_list(CLI::App& app, const std::string& name, std::vector<T>& values,
                             std::vector<std::pair<std::string, T>> choices, const std::string& help) {
  CLI::Option* opt = app.add_option_function<std::vector<std::string>>(
      name,
      [&values, choices](const std::vector<std::string>& given) {
        for (const std::string& g : given) {
          for (const auto& [word, value] : choices) {
            if (word == g && std::find(values.begin(), values.end(), value) == values.end()) values.push_back(value);
          }
        }
      },
      help);
  opt->expected(1);  // one word or list per use: a value after it is the next argument
  opt->allow_extra_args(false);
  opt->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  opt->delimiter(',');
  opt->check(detail::choice_check(choices));
  opt->type_name(detail::choice_words(choices));  // the words alone: shell completion offers them
  if (!choices.empty()) opt->default_str(choices.front().first);
  return opt;
}

}  // namespace shbake::cli
