// SPDX-License-Identifier: MIT
// The records every output shares (tool header, colour space, frame convention, source map
// and its layout, projection, ...) are defined once, in formats/common.schema.json, and the
// other schemas refer to them with "$ref": "common.schema.json#/definitions/NAME". Checked
// here: no schema keeps its own copy of a common definition (a pasted copy would drift), every
// reference resolves, and a rule that lives only in the common file is enforced through each
// schema that refers to it, on the documents the tool really writes.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_unit_io_schema_records_test {

namespace t = shbake::test;
using Json = nlohmann::json;

constexpr const char* kCommon = "common.schema.json";
const std::string kCommonRef = std::string(kCommon) + "#/definitions/";

std::filesystem::path formats_dir() { return std::filesystem::path(t::source_dir()) / "formats"; }

Json load_schema(const std::string& file) { return Json::parse(t::read_bytes((formats_dir() / file).string())); }

std::vector<std::string> schema_files_but_common() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(formats_dir())) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".schema.json") && name != kCommon) files.push_back(name);
  }
  return files;
}

Json without_description(Json v) {
  if (v.is_object()) v.erase("description");
  return v;
}

// Calls `visit(pointer, value)` for every value of `node`.
template <class Visit>
void walk(const Json& node, const std::string& pointer, const Visit& visit) {
  visit(pointer, node);
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) walk(value, pointer + "/" + key, visit);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) walk(node[i], pointer + "/" + std::to_string(i), visit);
  }
}

// The common definitions a "$ref" string names ("common.schema.json#/definitions/source/..."
// names source), or "" for a reference elsewhere.
std::string common_name(const std::string& ref, const std::string& prefix) {
  if (!ref.starts_with(prefix)) return {};
  const std::string rest = ref.substr(prefix.size());
  return rest.substr(0, rest.find('/'));
}

std::set<std::string> names_referred(const Json& schema, const std::string& prefix) {
  std::set<std::string> names;
  walk(schema, "", [&](const std::string&, const Json& v) {
    if (v.is_object() && v.contains("$ref") && v["$ref"].is_string()) {
      const std::string name = common_name(v["$ref"].get<std::string>(), prefix);
      if (!name.empty()) names.insert(name);
    }
  });
  return names;
}

TEST_CASE("no schema keeps its own copy of a definition of common.schema.json", "[io][schema]") {
  const Json common = load_schema(kCommon);
  const Json& defs = common["definitions"];
  REQUIRE(defs.size() >= 20);
  // Which common definitions each common definition uses ("#/definitions/xy" in color_space).
  std::map<std::string, std::set<std::string>> uses;
  for (const auto& [name, body] : defs.items()) uses[name] = names_referred(body, "#/definitions/");

  std::map<std::string, std::set<std::string>> referrers;  // common definition -> schemas
  for (const std::string& file : schema_files_but_common()) {
    const Json schema = load_schema(file);
    if (schema.contains("definitions")) {
      for (const auto& [name, body] : schema["definitions"].items()) {
        INFO(file << " defines " << name << ", which common.schema.json defines");
        CHECK_FALSE(defs.contains(name));
      }
    }
    walk(schema, "", [&](const std::string& pointer, const Json& v) {
      if (!v.is_object()) return;
      for (const auto& [name, body] : defs.items()) {
        // Records (objects with properties) and word lists; a 3-number array is no copy.
        if (!body.contains("properties") && !body.contains("enum")) continue;
        INFO(file << pointer << " is a copy of common.schema.json#/definitions/" << name);
        CHECK(without_description(v) != without_description(body));
        if (body.contains("enum") && v.contains("enum")) CHECK(v["enum"] != body["enum"]);
      }
      if (v.contains("$ref") && v["$ref"].get<std::string>().starts_with(kCommonRef)) {
        const std::string pointer_in_common = v["$ref"].get<std::string>().substr(std::string(kCommon).size() + 1);
        INFO(file << pointer << ": " << v["$ref"] << " names nothing in common.schema.json");
        CHECK(common.contains(Json::json_pointer(pointer_in_common)));
      }
    });
    std::vector<std::string> todo;
    for (const std::string& name : names_referred(schema, kCommonRef)) todo.push_back(name);
    while (!todo.empty()) {
      const std::string name = todo.back();
      todo.pop_back();
      if (!referrers[name].insert(file).second) continue;
      for (const std::string& used : uses[name]) todo.push_back(used);
    }
  }
  // Each common definition is shared: two schemas or more reach it. A definition only one
  // schema uses belongs in that schema; one nobody reaches is dead (or its referrers were
  // renamed and this test would no longer check them).
  for (const auto& [name, body] : defs.items()) {
    INFO("common.schema.json#/definitions/" << name << " is reached by " << referrers[name].size() << " schemas");
    CHECK(referrers[name].size() >= 2);
  }
  // Every schema refers to the common file but sh-rotation-list (a list of names and rotations).
  std::set<std::string> referring;
  for (const auto& [name, files] : referrers) referring.insert(files.begin(), files.end());
  CHECK(referring.size() == schema_files_but_common().size() - 1);
  // sh-coefficients, irradiance, both representation files, preview, verify; and info and
  // manifest for the layout, the engine targets for the colour space.
  CHECK(referrers["layout"].size() >= 8);
  CHECK(referrers["color_space"].size() >= 7);
}

// One written document, the schema it follows, and where in it the common records sit.
struct Written {
  std::string schema;
  Json document;
  std::string layout;       // JSON pointer of a layout word, or ""
  std::string color_space;  // JSON pointer of a common colour-space record, or ""
};

Json run_json(const std::vector<std::string>& args, const std::string& out) {
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return Json::parse(t::read_bytes(out));
}

std::vector<Written> written_documents(t::TempDir& dir) {
  const std::string map = dir.file("sky.exr");
  constexpr int kW = 64, kH = 32;
  std::vector<float> pixels(kW * kH * 3);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = 0.25f + 0.5f * static_cast<float>(i % 7) / 7.0f;
  t::write_image(map, kW, kH, pixels);
  const std::string coeffs = dir.file("c.json");
  std::vector<Written> docs;
  docs.push_back({"sh-coefficients.schema.json", run_json({"project", map, "-o", coeffs, "--lmax", "2"}, coeffs),
                  "/source/layout", "/color_space"});
  const std::string irr = dir.file("i.json");
  docs.push_back({"irradiance.schema.json", run_json({"irradiance", map, "-o", irr}, irr), "/source/layout",
                  "/color_space"});
  const std::string table = dir.file("table.json");
  docs.push_back({"irradiance-representations.schema.json",
                  run_json({"irradiance", map, "-o", table, "--representations", "--lmax", "3"}, table),
                  "/source/layout", "/color_space"});
  const std::string rep = dir.file("rep.json");
  docs.push_back({"irradiance-representation.schema.json",
                  run_json({"irradiance", map, "-o", rep, "--max-irradiance-error", "0.5", "--lmax", "3"}, rep),
                  "/source/layout", "/color_space"});
  const std::string unity = dir.file("unity.json");
  docs.push_back({"irradiance-targets.schema.json", run_json({"irradiance", map, "--target", "unity", "-o", unity}, unity),
                  "", "/shbake/color_space"});
  const std::string preview = dir.file("preview");
  docs.push_back({"preview.schema.json", run_json({"preview", map, coeffs, "-o", preview, "--width", "64"},
                                                  preview + "/preview.json"),
                  "/map/layout", "/color_space"});
  const std::string verify = dir.file("v.json");
  docs.push_back({"verify.schema.json",
                  run_json({"verify", map, coeffs, "--json", "-o", verify, "--normals", "64", "--reference-level", "4"},
                           verify),
                  "/map/layout", "/color_space"});
  const std::string info = dir.file("info.json");
  docs.push_back({"info.schema.json", run_json({"info", map, "--json", "-o", info}, info), "/layout/name", ""});
  docs.push_back({"manifest.schema.json",
                  Json::parse(R"({"format": "shbake.manifest", "schema_version": 1, "output": "baked",
                                  "defaults": {"layout": "latlong"},
                                  "environments": [{"name": "sky", "path": "sky.exr", "layout": "auto"}]})"),
                  "/environments/0/layout", ""});
  return docs;
}

TEST_CASE("a rule that lives only in common.schema.json is enforced through each schema that refers to it",
          "[io][schema]") {
  t::TempDir dir;
  for (Written& w : written_documents(dir)) {
    INFO(w.schema);
    REQUIRE(t::schema_violations(w.document.dump(), w.schema).empty());
    // The schema itself holds neither the layout list nor the colour-space record: a refusal
    // below comes through its "$ref" into common.schema.json.
    const std::string text = t::read_bytes((formats_dir() / w.schema).string());
    if (!w.layout.empty()) {
      CHECK(text.find("\"mirrorball\"") == std::string::npos);
      const Json::json_pointer at(w.layout);
      REQUIRE(w.document.contains(at));
      Json bad = w.document;
      bad[at] = "hexagon";  // no layout of common.schema.json#/definitions/layout
      INFO(w.layout << " = hexagon");
      CHECK_FALSE(t::schema_violations(bad.dump(), w.schema).empty());
    }
    if (!w.color_space.empty()) {
      CHECK(text.find("\"PRIMARIES header line\"") == std::string::npos);
      const Json::json_pointer at(w.color_space);
      REQUIRE(w.document.contains(at));
      Json bad = w.document;
      bad[at].erase("working");  // required by common.schema.json#/definitions/color_space
      INFO(w.color_space << " without working");
      CHECK_FALSE(t::schema_violations(bad.dump(), w.schema).empty());
    }
  }
}

}  // namespace t_unit_io_schema_records_test
