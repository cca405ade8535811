// SPDX-License-Identifier: MIT
// The records every output shares (colour space, frame convention, source, projection) are
// spelled out in formats/sh-coefficients.schema.json and copied into the "definitions" of
// every other schema that embeds them, so that each schema file stands alone. The copies
// must not drift: a field added to the coefficient file's projection record (and written
// by every command) would otherwise fail validation in the schemas that were not updated.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "support/maps.h"
#include "support/run.h"

namespace t_unit_io_schema_records_test {

namespace t = shbake::test;
using Json = nlohmann::json;

TEST_CASE("shared records are identical in every schema that embeds them", "[io][schema]") {
  const std::filesystem::path formats = std::filesystem::path(t::source_dir()) / "formats";
  const Json coeff = Json::parse(t::read_bytes((formats / "sh-coefficients.schema.json").string()));
  int copies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(formats)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json" || name == "sh-coefficients.schema.json") continue;
    const Json schema = Json::parse(t::read_bytes(entry.path().string()));
    if (!schema.contains("definitions")) continue;
    for (const char* record : {"color_space", "convention", "source", "projection"}) {
      if (!schema["definitions"].contains(record)) continue;
      INFO(name << ": definitions." << record << " differs from sh-coefficients.schema.json");
      CHECK(schema["definitions"][record] == coeff["properties"][record]);
      ++copies;
    }
  }
  // irradiance (4), verify (3) and preview (3) embed them today; fewer means a schema was
  // renamed or stopped embedding them and this test no longer checks what it should.
  CHECK(copies >= 10);
}

}  // namespace t_unit_io_schema_records_test
