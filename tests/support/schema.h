// SPDX-License-Identifier: MIT
// Validation of JSON text against the project's schemas in formats/, with a real JSON
// Schema (draft-07) validator: valijson.
#pragma once

#include <string>

namespace shbake::test {

/// Empty when `json_text` is valid against formats/<schema_file>; otherwise one line per
/// violation ("<json pointer>: <description>").
std::string schema_violations(const std::string& json_text, const std::string& schema_file);

}  // namespace shbake::test

/// Catch2 check that `text` validates against formats/`schema`.
#define SHBAKE_CHECK_SCHEMA(text, schema) \
  CHECK(::shbake::test::schema_violations((text), (schema)) == std::string())
