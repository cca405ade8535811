// SPDX-License-Identifier: MIT
// Deterministic JSON text for every file shbake writes (internal to src/io).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace shbake::io {

using Json = nlohmann::ordered_json;

/// Pretty-prints with two-space indentation, keeping keys in insertion order, except that an
/// array holding only numbers, strings, booleans or nulls is written on one line
/// ([0.5, 1, 2]). Numbers use nlohmann's shortest round-trip form. Ends with a newline.
std::string to_json_text(const Json& value);

}  // namespace shbake::io
