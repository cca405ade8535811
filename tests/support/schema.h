// SPDX-License-Identifier: MIT
// Validation of JSON text against the project's schemas in formats/, with a real JSON
// Schema (draft-07) validator: valijson. A "$ref" to a sibling file
// ("common.schema.json#/definitions/NAME") is followed by reading that file from formats/.
// valijson keys a local "#/definitions/NAME" by its pointer alone, whatever the file, so no
// schema may define a name that common.schema.json defines (schema_records_test checks it).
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
