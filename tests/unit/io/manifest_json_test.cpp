// SPDX-License-Identifier: MIT
// Scene manifests and bake records: what parse_manifest accepts (and that the schema agrees),
// the one-line errors for what it refuses, and records that read back to what was written.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/bake_record.h"
#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "io/manifest_json.h"
#include "io/rotation_table_io.h"
#include "support/schema.h"

namespace t_unit_io_manifest_json_test {

namespace io = shbake::io;
namespace t = shbake::test;
using Json = nlohmann::json;

namespace {

Json minimal() {
  return Json::parse(R"({"format": "shbake.manifest", "schema_version": 1, "output": "out",
                         "environments": [{"name": "sky", "path": "sky.exr"}]})");
}

// The error parse_manifest gives, or "" if it accepts the manifest.
std::string parse_error(const Json& m) {
  try {
    io::parse_manifest(m.dump(), "scene.json");
    return "";
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::invalid_input);
    return e.what();
  }
}

}  // namespace

TEST_CASE("parse_manifest reads every field the schema describes", "[io][manifest]") {
  const Json m = Json::parse(R"({
    "format": "shbake.manifest", "schema_version": 1, "output": "baked/scene",
    "quality": "reference", "working_color_space": "ACEScg", "ocio_config": "cfg/studio.ocio",
    "defaults": {"layout": "latlong", "targets": ["unity"], "max_pixels": 1000000, "max_resolution": 64},
    "degree": {"max_error": 0.02, "max_error_angle": 60, "max_lmax": 24},
    "brdf_texture": {"form": "isotropic", "resolution": 128, "pixel_type": "half"},
    "rotation_tables": [{"kind": "frames", "grid": "octahedral", "resolution": 16, "storage": "angles"}],
    "materials": [{"name": "floor", "model": "ggx", "roughness": 0.4, "f0": 0.05, "max_error_angle": 45}],
    "environments": [
      {"name": "cube", "path": ["px.exr", "nx.exr", "py.exr", "ny.exr", "pz.exr", "nz.exr"],
       "rotation": ["zyz-deg:90,0,0"], "lmax": 6, "color_space": "srgb_texture", "materials": ["floor"],
       "max_resolution": 32}
    ]})");
  SHBAKE_CHECK_SCHEMA(m.dump(), "manifest.schema.json");
  const io::ManifestDocument d = io::parse_manifest(m.dump(), "scene.json");
  CHECK(d.output == "baked/scene");
  CHECK(d.quality == "reference");
  CHECK(d.working_color_space == "ACEScg");
  CHECK(d.ocio_config == "cfg/studio.ocio");
  CHECK(d.defaults.layout == "latlong");
  CHECK(d.defaults.max_pixels == 1000000);
  CHECK(d.defaults.max_resolution == 64);
  CHECK(d.defaults.targets == std::vector<std::string>{"unity"});
  CHECK(d.degree.max_error == 0.02);
  CHECK(d.degree.max_lmax == 24);
  CHECK(d.brdf_texture.resolution == 128);
  REQUIRE(d.rotation_tables.size() == 1);
  CHECK(d.rotation_tables[0].grid == "octahedral");
  REQUIRE(d.materials.size() == 1);
  CHECK(d.materials[0].roughness == 0.4);
  CHECK(!d.materials[0].alpha);
  CHECK(d.materials[0].degree.max_error_angle == 45);
  REQUIRE(d.environments.size() == 1);
  const io::ManifestEnvironment& e = d.environments[0];
  CHECK(e.paths.size() == 6);
  CHECK(e.paths[5] == "nz.exr");
  CHECK(e.rotation == std::vector<std::string>{"zyz-deg:90,0,0"});
  CHECK(e.lmax == 6);
  CHECK(e.settings.color_space == "srgb_texture");
  CHECK(e.settings.max_resolution == 32);
  CHECK(!e.settings.layout);  // taken from defaults by the plan, not here
}

TEST_CASE("JSON numbers beyond double's range are invalid input in every JSON reader, not a crash",
          "[io][manifest][json]") {
  // nlohmann-json reports them as out_of_range, not parse_error; the readers caught only
  // the latter, so the exception escaped (fuzz/regressions/fuzz_json/json-number-overflow).
  const std::string text = R"({"format": "shbake.manifest", "schema_version": 1, "output": 777777E77777})";
  CHECK_THROWS_WITH(io::parse_manifest(text, "scene.json"),
                    Catch::StartsWith("scene.json: reading the manifest: not valid JSON"));
  CHECK_THROWS_AS(io::parse_manifest(text, "scene.json"), shbake::Error);
  // The other three readers that parse JSON text.
  const std::string number = R"({"lmax": 777777E77777})";
  CHECK_THROWS_WITH(io::parse_coeff_json(number, "c.json"), Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(io::parse_irradiance_json(number, "i.json"), Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(io::parse_rotation_list(number, "r.json"), Catch::Contains("not valid JSON"));
}

TEST_CASE("parse_manifest with allow_outside accepts paths outside the manifest's folder",
          "[io][manifest]") {
  io::ManifestParseOptions outside;
  outside.allow_outside = true;
  for (const std::string output : {"/tmp/out", "out/../..", "../shared"}) {
    INFO(output);
    Json m = minimal();
    m["output"] = output;
    CHECK(io::parse_manifest(m.dump(), "scene.json", outside).output == output);
    CHECK_THROWS_WITH(io::parse_manifest(m.dump(), "scene.json"), Catch::Contains("--allow-outside"));
  }
  // Input paths too: absolute, or with .. (as the output folder, even .. that stays inside).
  for (const std::string path : {"/maps/sky.exr", "../maps/sky.exr", "a/../sky.exr"}) {
    INFO(path);
    Json m = minimal();
    m["environments"][0]["path"] = path;
    m["ocio_config"] = path;
    m["materials"] = Json::array({Json{{"name", "m"}, {"model", "measured"}, {"merl", path}}});
    const io::ManifestDocument d = io::parse_manifest(m.dump(), "scene.json", outside);
    CHECK(d.environments[0].paths[0] == path);
    CHECK(d.ocio_config == path);
    CHECK(d.materials[0].merl == path);
    CHECK_THROWS_WITH(io::parse_manifest(m.dump(), "scene.json"), Catch::Contains("--allow-outside permits it"));
  }
}

TEST_CASE("parse_manifest refuses what the schema refuses, naming the field", "[io][manifest]") {
  struct Case {
    std::string pointer;  // where to change the minimal manifest (JSON pointer)
    Json value;
    std::string message;
  };
  const std::vector<Case> cases{
      {"/format", "shbake.scene", "format: expected \"shbake.manifest\""},
      {"/schema_version", 2, "schema_version: expected 1"},
      {"/output", "/tmp/out", "output: '/tmp/out' is an absolute path"},
      {"/output", "out/../..", "output: 'out/../..' leaves the manifest's folder"},
      {"/environments/0/path", "/maps/sky.exr", "environments[0].path: '/maps/sky.exr' is an absolute path"},
      {"/environments/0/path", "../sky.exr", "environments[0].path: '../sky.exr' leaves the manifest's folder"},
      {"/environments/0/path", std::string("sky.exr\0x", 9), "environments[0].path: 'sky.exr"},
      {"/environments/0/path", Json::array({"a", "b", "c", "d", "e", "/f"}), "environments[0].path[5]: '/f' is an absolute path"},
      {"/environments/0/max_pixels", 9223372036854775808ULL,
       "environments[0].max_pixels: 9223372036854775808 is out of range (expected 1..9223372036854775807)"},
      {"/environments/0/max_pixels", 18446744073709551615ULL,
       "environments[0].max_pixels: 18446744073709551615 is out of range"},
      {"/degree", Json{{"max_error_angle", 0}}, "degree.max_error_angle: 0 is out of range (expected (0, 90])"},
      {"/materials", Json::array({Json{{"name", "m"}, {"model", "ggx"}, {"alpha", 1.5}}}),
       "materials[0].alpha: 1.5 is out of range (expected 0.001 to 1)"},
      {"/materials", Json::array({Json{{"name", "m"}, {"model", "ggx"}, {"roughness", 0}}}),
       "materials[0].roughness: 0 is out of range (expected (0, 1])"},
      {"/materials", Json::array({Json{{"name", "m"}, {"model", "phong"}, {"exponent", -2}}}),
       "materials[0].exponent: -2 is out of range (expected 0 to 1000000)"},
      {"/materials", Json::array({Json{{"name", "m"}, {"model", "phong"}, {"exponent", 2e6}}}),
       "materials[0].exponent: 2000000.0 is out of range (expected 0 to 1000000)"},
      {"/environments/0/path", Json::array({"a.exr", "b.exr"}), "environments[0].path: expected a file name, or an array of six"},
      {"/environments/0/name", "sky/../x", "environments[0].name: 'sky/../x' is not a plain name"},
      {"/environments/0/lmax", 65, "environments[0].lmax: 65 is out of range (expected 0..64)"},
      {"/environments/0/lmax", 2.5, "environments[0].lmax: expected an integer"},
      {"/environments/0/colour_space", "ACEScg", "environments[0].colour_space: unknown field"},
      {"/environments", Json::array(), "environments: expected a non-empty array"},
      {"/materials", Json::array({Json{{"name", "m"}}}), "materials[0].model: missing (required)"},
      {"/defaults", Json{{"targets", "unity"}}, "defaults.targets: expected an array of strings"},
      {"/defaults", Json{{"max_resolution", 0}}, "defaults.max_resolution: 0 is out of range (expected 1..1048576)"},
  };
  for (const Case& c : cases) {
    INFO(c.pointer << " = " << c.value.dump());
    Json m = minimal();
    m[Json::json_pointer(c.pointer)] = c.value;
    CHECK(t::schema_violations(m.dump(), "manifest.schema.json") != "");
    CHECK_THAT(parse_error(m), Catch::StartsWith("scene.json: reading the manifest: " + c.message));
  }
  CHECK(parse_error(minimal()).empty());
  // NUL in any string, a path or not (the schema restricts only paths).
  Json nul = minimal();
  nul["environments"][0]["layer"] = std::string("a\0b", 3);
  CHECK_THAT(parse_error(nul), Catch::StartsWith("scene.json: reading the manifest: environments[0].layer: "
                                                 "'a\\x00b' holds a NUL character"));
  CHECK_THAT(parse_error(Json("[")), Catch::Contains("expected a JSON object"));
  try {
    io::parse_manifest("{", "scene.json");
    FAIL("accepted invalid JSON");
  } catch (const shbake::Error& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("scene.json: reading the manifest: not valid JSON"));
  }
}

TEST_CASE("bake records read back to what was written, anything else is no record", "[io][manifest]") {
  io::BakeRecord r;
  r.output = "sky.radiance.json";
  r.output_sha256 = std::string(64, 'a');
  r.inputs = {{"maps/sky.exr", std::string(64, 'b')}};
  r.options = "item = environment\nlmax = 2\n";
  r.options_sha256 = std::string(64, 'c');
  r.tool_version = "0.1.0";
  r.degree_choice = io::DegreeChoiceRecord{7, 0.0099, {0.1, -0.2, 0.974679434480896}, {0.9, 0.5, 1.0 / 3.0}};
  const std::string text = io::format_bake_record(r);
  SHBAKE_CHECK_SCHEMA(text, "bake-record.schema.json");
  const std::optional<io::BakeRecord> back = io::parse_bake_record(text);
  REQUIRE(back);
  CHECK(back->output == r.output);
  CHECK(back->inputs == r.inputs);
  CHECK(back->options == r.options);
  CHECK(back->tool_version == r.tool_version);
  CHECK(back->degree_choice == r.degree_choice);  // doubles exactly (round-trip form)
  CHECK(!io::parse_bake_record("{}"));
  CHECK(!io::parse_bake_record("not json"));
  CHECK(!io::parse_bake_record(R"({"format": "shbake.bake-record", "schema_version": 2})"));
  CHECK(io::record_path("out/sky.radiance.json") == "out/.shbake/sky.radiance.json.record.json");
}

}  // namespace t_unit_io_manifest_json_test
