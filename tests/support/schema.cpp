// SPDX-License-Identifier: MIT
#include "support/schema.h"

#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "support/run.h"

namespace shbake::test {
namespace {

nlohmann::json load_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

std::string formats_dir() { return source_dir() + "/formats/"; }

// valijson's fetch-document callback for a "$ref" into another file: the schemas refer to
// their siblings ("common.schema.json#/definitions/NAME"; valijson does not apply "$id",
// so the URI arrives as written), and an absolute https://shbake.dev/formats/FILE names
// the same file, so the file is the URI's last path segment, read from formats/.
const nlohmann::json* fetch_sibling_schema(const std::string& uri) {
  const std::string file = uri.substr(uri.find_last_of('/') + 1);
  return new nlohmann::json(load_json_file(formats_dir() + file));
}

void free_sibling_schema(const nlohmann::json* document) { delete document; }

}  // namespace

std::string schema_violations(const std::string& json_text, const std::string& schema_file) {
  const nlohmann::json schema_doc = load_json_file(formats_dir() + schema_file);
  valijson::Schema schema;
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
  parser.populateSchema(schema_adapter, schema, fetch_sibling_schema, free_sibling_schema);

  nlohmann::json target;
  try {
    target = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    return std::string("not JSON: ") + e.what();
  }
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target_adapter(target);
  if (validator.validate(schema, target_adapter, &results)) return {};
  std::ostringstream out;
  valijson::ValidationResults::Error error;
  while (results.popError(error)) {
    for (const auto& c : error.context) out << c;
    out << ": " << error.description << '\n';
  }
  return out.str();
}

}  // namespace shbake::test
