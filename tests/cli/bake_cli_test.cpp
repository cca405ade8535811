// SPDX-License-Identifier: MIT
// `shbake bake` end to end: plans (--dry-run), what a bake writes (checked against the
// single-purpose commands, which compute the same things on their own), up-to-date skips,
// failures that do not stop the other items, path safety, depfiles, progress and two
// concurrent bakes. Every JSON file is validated against its schema.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

#include "cli/exit_codes.h"
#include "io/color.h"
#include "support/maps.h"
#include "support/merl_writer.h"
#include "support/brdf_texture_files.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/tools.h"

namespace t_cli_bake_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using Json = nlohmann::json;
using shbake::cli::ExitCode;

namespace {

int code(ExitCode c) { return static_cast<int>(c); }

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

// A smooth synthetic sky: brighter towards +Y, tinted, strictly positive.
void write_sky(const std::string& path, double gain) {
  t::write_image(path, 32, 16, t::render_latlong(32, 16, [gain](shbake::Vec3 d) {
                   return t::Rgb{gain * (1.5 + d.y), gain * (1.0 + 0.5 * d.x), gain * (0.8 + 0.3 * d.z)};
                 }));
}

Json base_manifest() {
  return Json{{"format", "shbake.manifest"}, {"schema_version", 1}, {"output", "out"}};
}

void write_manifest(const std::string& path, const Json& m) {
  const std::string text = m.dump(2);
  SHBAKE_CHECK_SCHEMA(text, "manifest.schema.json");
  t::write_bytes(path, text);
}

Json dry_run_json(const std::string& manifest) {
  const t::RunResult r = t::run_shbake({"bake", manifest, "--dry-run", "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "bake-plan.schema.json");
  return Json::parse(r.out);
}

std::vector<std::string> output_files(const Json& item) {
  std::vector<std::string> files;
  for (const Json& o : item["outputs"]) files.push_back(fs::path(o["path"].get<std::string>()).filename().string());
  return files;
}

std::set<std::string> folder_entries(const fs::path& p) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(p)) out.insert(e.path().filename().string());
  return out;
}

// The material of the acceptance case: GGX alpha 0.1. At the default max_error_angle (90:
// every texel, the rim included) no lmax <= 32 keeps a grazing GGX lobe within 1 %; within
// 60 degrees it takes lmax 29 and a minute of a Debug build. The tests bound 5 % of the
// energy for views within 45 degrees on a 4 x 4 texture (lmax 16, under a second).
Json ggx_material() {
  return Json{{"name", "floor"}, {"model", "ggx"}, {"alpha", 0.1}, {"max_error", 0.05}, {"max_error_angle", 45}};
}
const std::vector<std::string> kGgxBrdfArgs{"brdf", "--model", "ggx", "--alpha", "0.1", "--resolution", "4",
                                            "--max-error", "0.05", "--max-error-angle", "45"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Coefficient arrays of an SH file, flattened.
std::vector<double> coefficient_values(const Json& doc) {
  std::vector<double> v;
  for (const Json& row : doc["coefficients"]) {
    for (const Json& x : row) v.push_back(x.get<double>());
  }
  return v;
}

}  // namespace

TEST_CASE("bake --dry-run of a diffuse-only scene plans lmax 2 and no BRDF texture", "[cli][bake]") {
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file("studio.exr"));
  Json m = base_manifest();
  m["materials"] = Json::array({Json{{"name", "wall"}, {"model", "lambert"}, {"albedo", 0.7}}});
  m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "studio.exr"}, {"targets", {"unity", "filament"}}}});
  m["rotation_tables"] = Json::array({Json{{"kind", "x90"}}});
  write_manifest(dir.file("scene.json"), m);
  const Json plan = dry_run_json(dir.file("scene.json"));
  CHECK(plan["lmax"] == 2);
  REQUIRE(plan["items"].size() == 1);  // no BRDF texture, no rotation table
  const Json& env = plan["items"][0];
  CHECK(env["kind"] == "environment");
  CHECK(env["lmax"] == 2);
  CHECK(env["materials"] == Json::array({"wall"}));
  int width = 0, height = 0;
  t::read_image_rgb(sample_map(), width, height);  // read by OpenImageIO directly
  CHECK(env["texels"] == width * height);
  CHECK(env["cost"] == 9.0 * width * height);  // texels x (lmax + 1)^2
  CHECK(env["up_to_date"] == false);
  CHECK(output_files(env) == std::vector<std::string>{"studio.radiance.json", "studio.irradiance.json",
                                                      "studio.unity.json", "studio.filament.txt"});
  CHECK_THAT(plan["notes"][0].get<std::string>(), Catch::Contains("rotation table x90") && Catch::Contains("not written"));
  // Nothing written: not even the output folder.
  CHECK(folder_entries(dir.path()) == std::set<std::string>{"scene.json", "studio.exr"});

  // The text plan says the same.
  const t::RunResult text = t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"});
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("environment studio: lmax 2") && Catch::Contains("studio.unity.json"));
  CHECK_THAT(text.out, !Catch::Contains(".brdf.exr"));
}

TEST_CASE("bake --dry-run with a GGX alpha 0.1 material plans the lmax that material needs",
          "[cli][bake]") {
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file("studio.exr"));
  Json m = base_manifest();
  m["brdf_texture"] = Json{{"resolution", 4}};
  m["materials"] = Json::array({ggx_material(), Json{{"name", "wall"}, {"model", "lambert"}}});
  m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "studio.exr"}},
                                   Json{{"name", "plain"}, {"path", "studio.exr"}, {"materials", {"wall"}}}});
  m["rotation_tables"] = Json::array({Json{{"kind", "x90"}}});
  write_manifest(dir.file("scene.json"), m);
  const Json plan = dry_run_json(dir.file("scene.json"));
  REQUIRE(plan["items"].size() == 4);
  const Json& studio = plan["items"][0];
  const Json& plain = plan["items"][1];
  const Json& floor = plan["items"][2];
  const Json& table = plan["items"][3];
  CHECK(floor["name"] == "material floor");
  CHECK(floor["lit_by"] == Json::array({"studio"}));
  const int lmax = floor["lmax"];
  CHECK(lmax > 2);
  CHECK(studio["lmax"] == lmax);    // lights the GGX material
  CHECK(plain["lmax"] == 2);        // lights only the lambert one
  CHECK(table["lmax"] == lmax);
  CHECK(output_files(floor) == std::vector<std::string>{"floor.brdf.exr", "floor.brdf.json"});
  CHECK(output_files(table) == std::vector<std::string>{"rotation-x90.json", "rotation-x90.bin"});

  // Independent of the plan: `shbake brdf` with the same settings records the out-of-band
  // energy at every degree; lmax is the first whose worst texel is within the bound.
  const t::RunResult brdf = t::run_shbake(with(kGgxBrdfArgs, {"-o", dir.file("ggx.exr")}));
  INFO(brdf.err);
  REQUIRE(brdf.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("ggx.json")), "brdf-sh-texture.schema.json");
  const Json sidecar = Json::parse(t::read_bytes(dir.file("ggx.json")));
  const Json& worst = sidecar["degree"]["worst_out_of_band_by_lmax"];
  REQUIRE(worst.size() > static_cast<std::size_t>(lmax));
  CHECK(worst[lmax].get<double>() <= 0.05);
  CHECK(worst[lmax - 1].get<double>() > 0.05);
}

TEST_CASE("bake --dry-run: a GGX material at the default max_error_angle fails with advice", "[cli][bake]") {
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file("studio.exr"));
  Json m = base_manifest();
  m["brdf_texture"] = Json{{"resolution", 8}};
  m["degree"] = Json{{"max_lmax", 8}};
  m["materials"] = Json::array({Json{{"name", "floor"}, {"model", "ggx"}, {"alpha", 0.1}}});
  m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "studio.exr"}}});
  write_manifest(dir.file("scene.json"), m);
  const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"});
  CHECK(r.exit_code == code(ExitCode::limit));
  CHECK_THAT(r.err, Catch::Contains("floor") && Catch::Contains("max_error_angle"));
}

TEST_CASE("bake: a GGX material with no degree setting is baked at max_lmax, as brdf does, and the plan says why",
          "[cli][bake]") {
  // `shbake brdf` with no bound stated bakes at --max-lmax when the default 1 % cannot be
  // met (a grazing GGX lobe at the rim texels); a manifest without degree settings does
  // the same. Expected: lmax 32 (the default max_lmax) for the material and the
  // environment, a note naming the material and the energy reached, and the bake succeeding
  // with the texture `shbake brdf` writes for the same options.
  t::TempDir dir;
  write_sky(dir.file("sky.exr"), 1.0);
  Json m = base_manifest();
  m["brdf_texture"] = Json{{"resolution", 4}};
  m["materials"] = Json::array({Json{{"name", "floor"}, {"model", "ggx"}, {"alpha", 0.1}}});
  m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "sky.exr"}}});
  write_manifest(dir.file("scene.json"), m);
  const Json plan = dry_run_json(dir.file("scene.json"));
  REQUIRE(plan["items"].size() == 2);
  CHECK(plan["items"][0]["lmax"] == 32);
  CHECK(plan["items"][1]["lmax"] == 32);
  REQUIRE(plan["notes"].size() == 1);
  CHECK_THAT(plan["notes"][0].get<std::string>(),
             Catch::StartsWith("material floor: no lmax <= 32 keeps the out-of-band energy within max_error 0.01"));
  const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("baking at lmax 32"));
  fs::create_directories(dir.path() / "cmd");
  t::RunOptions in_cmd;
  in_cmd.cwd = dir.file("cmd");
  const t::RunResult b = t::run_shbake({"brdf", "--model", "ggx", "--alpha", "0.1", "--resolution", "4", "-o", "floor.brdf.exr"}, in_cmd);
  INFO(b.err);
  REQUIRE(b.exit_code == 0);
  CHECK(t::read_bytes(dir.file("out/floor.brdf.exr")) == t::read_bytes(dir.file("cmd/floor.brdf.exr")));
  // The second plan takes the choice from the texture's record and says the same.
  const Json again = dry_run_json(dir.file("scene.json"));
  CHECK(again["notes"] == plan["notes"]);
}

namespace {

// A scene with two environments: the sample map (1024 x 512) lights a lambert material,
// a small synthetic sky (32 x 16) a GGX one, so that the degree-16 projection stays cheap.
// One engine target for both, and an x90 table.
void write_scene(const t::TempDir& dir) {
  fs::create_directories(dir.path() / "maps");
  fs::copy_file(sample_map(), dir.file("maps/studio.exr"));
  write_sky(dir.file("maps/sky.exr"), 1.0);
  Json m = base_manifest();
  m["brdf_texture"] = Json{{"resolution", 4}};
  m["materials"] = Json::array({ggx_material(), Json{{"name", "wall"}, {"model", "lambert"}}});
  m["defaults"] = Json{{"targets", {"three"}}};
  m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "maps/studio.exr"}, {"materials", {"wall"}}},
                                   Json{{"name", "sky"}, {"path", "maps/sky.exr"}}});
  m["rotation_tables"] = Json::array({Json{{"kind", "x90"}}});
  write_manifest(dir.file("scene.json"), m);
}

const std::vector<std::string> kSceneOutputs{
    "studio.radiance.json", "studio.irradiance.json", "studio.three.json", "sky.radiance.json",
    "sky.irradiance.json",  "sky.three.json",         "floor.brdf.exr",    "floor.brdf.json",
    "rotation-x90.json",    "rotation-x90.bin"};

// Validates every JSON file of a bake's output folder (and its records) against its schema.
void check_output_schemas(const fs::path& folder) {
  if (!fs::exists(folder)) return;
  const auto ends = [](const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
  };
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !ends(name, ".json")) continue;
    INFO(e.path());
    std::string schema = "irradiance-targets.schema.json";  // NAME.TARGET.json
    if (ends(name, ".record.json")) schema = "bake-record.schema.json";
    else if (ends(name, ".irradiance.json")) schema = "irradiance.schema.json";
    else if (ends(name, ".radiance.json")) schema = "sh-coefficients.schema.json";
    else if (ends(name, ".brdf.json")) schema = "brdf-sh-texture.schema.json";
    else if (name.rfind("rotation-", 0) == 0) schema = "sh-rotation-table.schema.json";
    SHBAKE_CHECK_SCHEMA(t::read_bytes(e.path().string()), schema);
  }
}

Json bake_report(const std::vector<std::string>& extra, const t::TempDir& dir, int expected_exit = 0) {
  std::vector<std::string> args{"bake", dir.file("scene.json"), "--report", dir.file("report.json")};
  args.insert(args.end(), extra.begin(), extra.end());
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  CHECK(r.exit_code == expected_exit);
  const std::string text = t::read_bytes(dir.file("report.json"));
  SHBAKE_CHECK_SCHEMA(text, "report.schema.json");
  check_output_schemas(dir.path() / "out");
  return Json::parse(text);
}

std::vector<std::string> statuses(const Json& report) {
  std::vector<std::string> s;
  for (const Json& i : report["items"]) s.push_back(i["name"].get<std::string>() + " " + i["status"].get<std::string>());
  return s;
}

void age(const fs::path& folder) {
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) fs::last_write_time(e.path(), fs::file_time_type::clock::now() - std::chrono::hours(1));
  }
}

std::map<std::string, fs::file_time_type> mtimes(const fs::path& folder) {
  std::map<std::string, fs::file_time_type> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.is_regular_file()) out[e.path().filename().string()] = fs::last_write_time(e.path());
  }
  return out;
}

}  // namespace

TEST_CASE("bake writes what the single-purpose commands write, valid against their schemas",
          "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  const Json report = bake_report({}, dir);
  CHECK(statuses(report) == std::vector<std::string>{"environment studio ok", "environment sky ok",
                                                     "material floor ok", "rotation table x90 ok"});
  std::set<std::string> expected(kSceneOutputs.begin(), kSceneOutputs.end());
  expected.insert(".shbake");
  CHECK(folder_entries(dir.path() / "out") == expected);
  const auto out = [&](const std::string& f) { return t::read_bytes(dir.file("out/" + f)); };
  SHBAKE_CHECK_SCHEMA(out("studio.radiance.json"), "sh-coefficients.schema.json");
  SHBAKE_CHECK_SCHEMA(out("sky.irradiance.json"), "irradiance.schema.json");
  SHBAKE_CHECK_SCHEMA(out("studio.three.json"), "irradiance-targets.schema.json");
  SHBAKE_CHECK_SCHEMA(out("floor.brdf.json"), "brdf-sh-texture.schema.json");
  SHBAKE_CHECK_SCHEMA(out("rotation-x90.json"), "sh-rotation-table.schema.json");
  for (const std::string& f : kSceneOutputs) {
    const std::string record = t::read_bytes(dir.file("out/.shbake/" + f + ".record.json"));
    SHBAKE_CHECK_SCHEMA(record, "bake-record.schema.json");
  }
  const Json floor = Json::parse(out("floor.brdf.json"));
  const int lmax = floor["lmax"];
  CHECK(report["lmax"] == lmax);

  // Radiance: the same numbers `shbake project` computes at that lmax, byte for byte.
  REQUIRE(t::run_shbake({"project", dir.file("maps/sky.exr"), "--lmax", std::to_string(lmax), "-o",
                         dir.file("p.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("p.json")), "sh-coefficients.schema.json");
  const Json radiance = Json::parse(out("sky.radiance.json"));
  CHECK(radiance["lmax"] == lmax);
  CHECK(coefficient_values(radiance) == coefficient_values(Json::parse(t::read_bytes(dir.file("p.json")))));
  CHECK(radiance["source"]["path"] == "maps/sky.exr");  // as the manifest names it
  CHECK(Json::parse(out("studio.radiance.json"))["lmax"] == 2);
  // Irradiance from that projection equals `shbake irradiance` of the coefficient file; the
  // direct lmax-2 projection of the map sums in another order (Projector lanes depend on
  // lmax), so it agrees to rounding: 1e-12 of the largest coefficient.
  REQUIRE(t::run_shbake({"irradiance", dir.file("p.json"), "-o", dir.file("e.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("e.json")), "irradiance.schema.json");
  CHECK(coefficient_values(Json::parse(out("sky.irradiance.json"))) ==
        coefficient_values(Json::parse(t::read_bytes(dir.file("e.json")))));
  REQUIRE(t::run_shbake({"irradiance", dir.file("maps/sky.exr"), "-o", dir.file("s.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("s.json")), "irradiance.schema.json");
  const std::vector<double> a = coefficient_values(Json::parse(out("sky.irradiance.json")));
  const std::vector<double> b = coefficient_values(Json::parse(t::read_bytes(dir.file("s.json"))));
  REQUIRE(a.size() == b.size());
  constexpr double kRoundingTolerance = 1e-12;  // relative; sums of 512 texels in double
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= kRoundingTolerance * std::abs(b[0]));
  // At lmax 2 the bake projects exactly as `shbake irradiance` does: the same numbers.
  REQUIRE(t::run_shbake({"irradiance", dir.file("maps/studio.exr"), "-o", dir.file("studio.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("studio.json")), "irradiance.schema.json");
  CHECK(coefficient_values(Json::parse(out("studio.irradiance.json"))) ==
        coefficient_values(Json::parse(t::read_bytes(dir.file("studio.json")))));
  // The engine export and the BRDF texture: byte for byte what the commands write.
  REQUIRE(t::run_shbake({"irradiance", dir.file("p.json"), "--target", "three", "-o", dir.file("three.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("three.json")), "irradiance-targets.schema.json");
  CHECK(Json::parse(out("sky.three.json"))["coefficients"] ==
        Json::parse(t::read_bytes(dir.file("three.json")))["coefficients"]);
  REQUIRE(t::run_shbake(with(kGgxBrdfArgs, {"-o", dir.file("floor.brdf.exr")})).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("floor.brdf.json")), "brdf-sh-texture.schema.json");
  CHECK(t::read_bytes(dir.file("floor.brdf.exr")) == out("floor.brdf.exr"));
  REQUIRE(t::run_shbake({"rotation-table", "--kind", "x90", "--lmax", std::to_string(lmax), "-o",
                         dir.file("rotation-x90.json")}).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("rotation-x90.json")), "sh-rotation-table.schema.json");
  CHECK(t::read_bytes(dir.file("rotation-x90.bin")) == out("rotation-x90.bin"));
}

TEST_CASE("brdf_texture.containers: a manifest writes the EXR parts, the KTX2 array or both, as brdf does",
          "[cli][bake][ktx2]") {
  // Expected: the bytes `shbake brdf` writes for the same material and options with
  // -o NAME.brdf.exr / -o NAME.brdf.ktx2 (and --ktx2-output), the sidecar naming its files;
  // the KTX2 array read back by ktx-parse (independent parser) with the sidecar's layer count.
  struct Case {
    Json containers;
    std::vector<std::string> files;  // besides floor.brdf.json
    std::vector<std::string> brdf_outputs;
  };
  const std::vector<Case> cases{
      {Json::array({"ktx2"}), {"floor.brdf.ktx2"}, {"-o", "floor.brdf.ktx2"}},
      {Json::array({"ktx2", "exr"}),
       {"floor.brdf.exr", "floor.brdf.ktx2"},
       {"-o", "floor.brdf.exr", "--ktx2-output", "floor.brdf.ktx2"}},
  };
  for (const Case& c : cases) {
    SECTION(c.containers.dump()) {
      t::TempDir dir;
      write_sky(dir.file("sky.exr"), 1.0);
      Json m = base_manifest();
      m["brdf_texture"] = Json{{"resolution", 4}, {"containers", c.containers}};
      m["materials"] = Json::array({ggx_material()});
      m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "sky.exr"}}});
      write_manifest(dir.file("scene.json"), m);
      const Json plan = dry_run_json(dir.file("scene.json"));
      std::vector<std::string> planned;
      for (const Json& item : plan["items"]) {
        if (item["kind"] == "material") planned = output_files(item);
      }
      std::vector<std::string> expected = c.files;
      expected.push_back("floor.brdf.json");
      CHECK(planned == expected);
      const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json")});
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      check_output_schemas(dir.path() / "out");
      fs::create_directories(dir.path() / "cmd");
      t::RunOptions in_cmd;
      in_cmd.cwd = dir.file("cmd");
      REQUIRE(t::run_shbake(with(kGgxBrdfArgs, c.brdf_outputs), in_cmd).exit_code == 0);
      for (const std::string& f : expected) {
        INFO(f);
        REQUIRE(fs::exists(dir.file("out/" + f)));
        CHECK(t::read_bytes(dir.file("out/" + f)) == t::read_bytes(dir.file("cmd/" + f)));
      }
      const Json sidecar = Json::parse(t::read_bytes(dir.file("out/floor.brdf.json")));
      const Json& files = sidecar["texture"]["files"];
      REQUIRE(files.size() == c.files.size());
      for (std::size_t k = 0; k < c.files.size(); ++k) CHECK(files[k]["file"] == c.files[k]);
      if (const auto k = t::read_ktx2(dir.file("out/floor.brdf.ktx2"))) {
        CHECK((*k)["layerCount"] == sidecar["texture"]["layers"]);
      }
    }
  }
}

TEST_CASE("bake skips what is up to date, rebuilds what changed, --force keeps identical bytes",
          "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  bake_report({}, dir);
  age(dir.path() / "out");
  const auto before = mtimes(dir.path() / "out");

  SECTION("a second run skips every item and touches nothing") {
    const Json r = bake_report({}, dir);
    CHECK(statuses(r) == std::vector<std::string>{"environment studio skipped", "environment sky skipped",
                                                  "material floor skipped", "rotation table x90 skipped"});
    CHECK(r["outputs"].size() == kSceneOutputs.size());
    for (const Json& o : r["outputs"]) CHECK(o["rewritten"] == false);
    CHECK(mtimes(dir.path() / "out") == before);
    CHECK(dry_run_json(dir.file("scene.json"))["items"][0]["up_to_date"] == true);
  }
  SECTION("--force bakes again but rewrites no identical file") {
    const Json r = bake_report({"--force"}, dir);
    CHECK(statuses(r)[0] == "environment studio ok");
    CHECK(mtimes(dir.path() / "out") == before);
  }
  SECTION("new content in one map rebuilds only that environment's outputs") {
    write_sky(dir.file("maps/sky.exr"), 2.0);
    const Json plan = dry_run_json(dir.file("scene.json"));
    CHECK(plan["items"][1]["up_to_date"] == false);
    CHECK_THAT(plan["items"][1]["state"].get<std::string>(), Catch::Contains("inputs changed"));
    const Json r = bake_report({}, dir);
    CHECK(statuses(r) == std::vector<std::string>{"environment studio skipped", "environment sky ok",
                                                  "material floor skipped", "rotation table x90 skipped"});
    const auto after = mtimes(dir.path() / "out");
    for (const std::string& f : kSceneOutputs) {
      INFO(f);
      CHECK((after.at(f) != before.at(f)) == (f.rfind("sky.", 0) == 0));
    }
  }
  SECTION("a changed option rebuilds the items it shapes; a damaged output is rebuilt") {
    Json m = Json::parse(t::read_bytes(dir.file("scene.json")));
    m["environments"][1]["targets"] = Json::array({"three", "unity"});
    write_manifest(dir.file("scene.json"), m);
    t::write_bytes(dir.file("out/floor.brdf.json"), "{}");
    const Json r = bake_report({}, dir);
    CHECK(statuses(r) == std::vector<std::string>{"environment studio skipped", "environment sky ok",
                                                  "material floor ok", "rotation table x90 skipped"});
    const auto after = mtimes(dir.path() / "out");
    CHECK(after.at("sky.radiance.json") == before.at("sky.radiance.json"));  // same bytes: kept
    CHECK(after.at("sky.three.json") == before.at("sky.three.json"));  // same bytes: kept
    CHECK(after.count("sky.unity.json") == 1);
    SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("out/floor.brdf.json")), "brdf-sh-texture.schema.json");
  }
}

TEST_CASE("a texture's record keeps its degree choice: later plans reuse it, and rebake the same bytes",
          "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  bake_report({}, dir);
  const std::string exr = t::read_bytes(dir.file("out/floor.brdf.exr"));
  const std::string sidecar = t::read_bytes(dir.file("out/floor.brdf.json"));
  const Json record = Json::parse(t::read_bytes(dir.file("out/.shbake/floor.brdf.exr.record.json")));
  CHECK(record["degree_choice"]["lmax"] == Json::parse(sidecar)["lmax"]);
  const auto floor_reason = [&] {
    const Json plan = dry_run_json(dir.file("scene.json"));
    for (const Json& item : plan["items"]) {
      if (item["name"] == "material floor") return item["lmax_reason"].get<std::string>();
    }
    return std::string();
  };
  CHECK_THAT(floor_reason(), Catch::Contains("choice kept in the texture's record"));
  // Without the texture the item is baked again from the kept choice: the same bytes,
  // worst_by_lmax included (the record holds the doubles in round-trip form).
  fs::remove(dir.file("out/floor.brdf.exr"));
  fs::remove(dir.file("out/floor.brdf.json"));
  const Json r = bake_report({}, dir);
  CHECK(statuses(r)[2] == "material floor ok");
  CHECK(t::read_bytes(dir.file("out/floor.brdf.exr")) == exr);
  CHECK(t::read_bytes(dir.file("out/floor.brdf.json")) == sidecar);
  // Other degree settings: the choice is made anew.
  Json m = Json::parse(t::read_bytes(dir.file("scene.json")));
  m["materials"][0]["max_error"] = 0.06;
  write_manifest(dir.file("scene.json"), m);
  CHECK_THAT(floor_reason(), !Catch::Contains("kept"));
}

TEST_CASE("an environment's rotation, colour space and layout are those of project's options", "[cli][bake]") {
  t::TempDir dir;
  write_sky(dir.file("sky.exr"), 1.0);
  Json m = base_manifest();
  m["defaults"] = Json{{"layout", "latlong"}, {"color_space", "ACEScg"}};
  m["environments"] = Json::array({Json{{"name", "turned"}, {"path", "sky.exr"}, {"lmax", 3},
                                        {"rotation", {"zyz-deg:90,0,0", "axis-angle-deg:1,0,0,30"}}},
                                   Json{{"name", "plain"}, {"path", "sky.exr"}, {"color_space", "lin_rec709"}}});
  write_manifest(dir.file("scene.json"), m);
  const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json")});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  check_output_schemas(dir.path() / "out");
  REQUIRE(t::run_shbake({"project", dir.file("sky.exr"), "--lmax", "3", "--layout", "latlong", "--input-colorspace",
                         "ACEScg", "--rotation", "zyz-deg:90,0,0", "--rotation", "axis-angle-deg:1,0,0,30", "-o",
                         dir.file("turned.json")}).exit_code == 0);
  REQUIRE(t::run_shbake({"project", dir.file("sky.exr"), "--layout", "latlong", "--input-colorspace", "lin_rec709",
                         "-o", dir.file("plain.json")}).exit_code == 0);
  for (const char* name : {"turned", "plain"}) {
    INFO(name);
    const std::string direct = t::read_bytes(dir.file(std::string(name) + ".json"));
    SHBAKE_CHECK_SCHEMA(direct, "sh-coefficients.schema.json");
    const Json a = Json::parse(t::read_bytes(dir.file("out/" + std::string(name) + ".radiance.json")));
    const Json b = Json::parse(direct);
    CHECK(coefficient_values(a) == coefficient_values(b));
    CHECK(a["convention"] == b["convention"]);
    CHECK(a["color_space"] == b["color_space"]);
  }
}

TEST_CASE("the manifest's quality and max_resolution are project's, recorded and in the options hash",
          "[cli][bake][quality]") {
  t::TempDir dir;
  // 256 x 128 texels: an 18 x 9 grid (9 rows: the fewest that carry lmax 8) has 202 texels
  // per cell, enough for it to be used (formats/conventions.md, "Quality": at least 8).
  t::write_image(dir.file("sky.exr"), 256, 128, t::render_latlong(256, 128, [](shbake::Vec3 d) {
                   return t::Rgb{1.5 + d.y + (d.x > 0.9 ? 50.0 : 0.0), 1.0 + 0.5 * d.x, 0.8 + 0.3 * d.z};
                 }));
  Json m = base_manifest();
  m["quality"] = "reference";
  m["defaults"] = Json{{"max_resolution", 9}};
  m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "sky.exr"}, {"lmax", 8}}});
  write_manifest(dir.file("scene.json"), m);
  CHECK(dry_run_json(dir.file("scene.json"))["quality"] == "reference");
  Json report = bake_report({}, dir);
  CHECK(statuses(report) == std::vector<std::string>{"environment sky ok"});
  const Json radiance = Json::parse(t::read_bytes(dir.file("out/sky.radiance.json")));
  const Json& p = radiance["projection"];
  CHECK(p["quality"] == "reference");
  CHECK(p["grid"] == Json{{"kind", "latlong"}, {"width", 18}, {"height", 9}});
  CHECK(p["max_resolution"] == 9);
  CHECK(p["exact_lmax"] == 4);
  // The same numbers as `shbake project` at those options, byte for byte.
  REQUIRE(t::run_shbake({"project", dir.file("sky.exr"), "--lmax", "8", "--quality", "reference", "--max-resolution",
                         "9", "-o", dir.file("p.json")}).exit_code == 0);
  const Json direct = Json::parse(t::read_bytes(dir.file("p.json")));
  SHBAKE_CHECK_SCHEMA(direct.dump(), "sh-coefficients.schema.json");
  CHECK(coefficient_values(radiance) == coefficient_values(direct));
  CHECK(radiance["projection"] == direct["projection"]);
  const Json record = Json::parse(t::read_bytes(dir.file("out/.shbake/sky.radiance.json.record.json")));
  CHECK_THAT(record["options"].get<std::string>(),
             Catch::Contains("quality = reference\n") && Catch::Contains("max_resolution = 9\n"));

  // Either setting changed: the environment is out of date and baked at the new setting.
  m["defaults"] = Json{{"max_resolution", 12}};
  write_manifest(dir.file("scene.json"), m);
  CHECK_THAT(dry_run_json(dir.file("scene.json"))["items"][0]["state"].get<std::string>(),
             Catch::Contains("options changed"));
  m.erase("defaults");
  m.erase("quality");  // the default: auto, which is reference
  write_manifest(dir.file("scene.json"), m);
  const Json plan = dry_run_json(dir.file("scene.json"));
  CHECK(plan["quality"] == "auto");
  CHECK_THAT(plan["items"][0]["state"].get<std::string>(), Catch::Contains("options changed"));
  report = bake_report({}, dir);
  CHECK(statuses(report) == std::vector<std::string>{"environment sky ok"});
  const Json plain = Json::parse(t::read_bytes(dir.file("out/sky.radiance.json")));
  CHECK(plain["projection"]["quality"] == "reference");
  CHECK(plain["projection"]["grid"]["kind"] == "source");
  CHECK(!plain["projection"].contains("max_resolution"));
}

TEST_CASE("a manifest max_resolution too coarse for the planned lmax is refused before anything is read",
          "[cli][bake][quality]") {
  // envmap/quality.h "Minimum height": lmax 8 needs a grid of at least 9 rows; the map need
  // not exist, the plan refuses first (exit 3, invalid input, as every bad manifest value).
  t::TempDir dir;
  Json m = base_manifest();
  m["defaults"] = Json{{"max_resolution", 8}};
  m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "missing.exr"}, {"lmax", 8}}});
  write_manifest(dir.file("scene.json"), m);
  for (const bool dry : {true, false}) {
    std::vector<std::string> args{"bake", dir.file("scene.json")};
    if (dry) args.push_back("--dry-run");
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == static_cast<int>(shbake::cli::ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("environments[0].max_resolution: max_resolution 8 is too coarse for lmax 8") &&
                          Catch::Contains("at least 9 rows"));
  }
  CHECK_FALSE(fs::exists(dir.file("out")));
}

TEST_CASE("a failing item does not stop the others, the exit code and the report say it failed",
          "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  fs::remove(dir.file("maps/studio.exr"));
  SECTION("--keep-going (the default)") {
    const Json r = bake_report({}, dir, code(ExitCode::io));
    CHECK(statuses(r) == std::vector<std::string>{"environment studio failed", "environment sky ok",
                                                  "material floor ok", "rotation table x90 ok"});
    CHECK_THAT(r["items"][0]["message"].get<std::string>(), Catch::Contains("maps/studio.exr"));
    CHECK(r["status"] == "failed");
    CHECK_THAT(r["error"]["message"].get<std::string>(), Catch::Contains("1 of 4 items failed"));
    CHECK(fs::exists(dir.file("out/sky.radiance.json")));
    CHECK(!fs::exists(dir.file("out/studio.radiance.json")));
  }
  SECTION("--no-keep-going stops at the first failure") {
    const Json r = bake_report({"--no-keep-going"}, dir, code(ExitCode::io));
    CHECK(statuses(r) == std::vector<std::string>{"environment studio failed", "environment sky skipped",
                                                  "material floor skipped", "rotation table x90 skipped"});
    CHECK_THAT(r["items"][1]["message"].get<std::string>(), Catch::Contains("not run"));
    CHECK(!fs::exists(dir.file("out/sky.radiance.json")));
  }
}

TEST_CASE("bake refuses manifests whose paths leave their folders, and links", "[cli][bake]") {
  t::TempDir dir;
  fs::copy_file(sample_map(), dir.file("studio.exr"));
  const auto attempt = [&](const Json& m) {
    t::write_bytes(dir.file("scene.json"), m.dump());
    return t::run_shbake({"bake", dir.file("scene.json")});
  };
  Json m = base_manifest();
  m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "studio.exr"}}});
  SECTION("an output folder with ..") {
    m["output"] = "out/../../elsewhere";
    const t::RunResult r = attempt(m);
    CHECK(r.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("scene.json: reading the manifest: output") && Catch::Contains(".."));
  }
  SECTION("an absolute path") {
    m["environments"][0]["path"] = dir.file("studio.exr");
    const t::RunResult r = attempt(m);
    CHECK(r.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("environments[0].path") && Catch::Contains("absolute"));
  }
  SECTION("a name that is not a plain file name") {
    m["environments"][0]["name"] = "../studio";
    CHECK_THAT(attempt(m).err, Catch::Contains("environments[0].name"));
  }
  SECTION("an output folder that is a link") {
    fs::create_directory(dir.file("real"));
    fs::create_directory_symlink(dir.file("real"), dir.file("out"));
    const t::RunResult r = attempt(m);
    CHECK(r.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("symbolic link"));
    CHECK(fs::is_empty(dir.file("real")));
  }
  SECTION("an output file that is a link") {
    fs::create_directory(dir.file("out"));
    t::write_bytes(dir.file("victim.json"), "keep");
    fs::create_symlink(dir.file("victim.json"), dir.file("out/studio.radiance.json"));
    const t::RunResult r = attempt(m);
    CHECK(r.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("studio.radiance.json") && Catch::Contains("symbolic link"));
    CHECK(t::read_bytes(dir.file("victim.json")) == "keep");
  }
  SECTION("an unknown field, model or target") {
    m["environments"][0]["targts"] = Json::array({"three"});
    CHECK_THAT(attempt(m).err, Catch::Contains("environments[0].targts: unknown field"));
    m["environments"][0].erase("targts");
    m["environments"][0]["targets"] = Json::array({"quake"});
    CHECK_THAT(attempt(m).err, Catch::Contains("'quake' is not one of three, unity"));
    m["environments"][0].erase("targets");
    m["quality"] = "fast";
    CHECK_THAT(attempt(m).err, Catch::Contains("quality: 'fast' is not one of auto, reference"));
    // The presets this version does not offer (envmap/quality.h): refused, saying what to use.
    for (const std::string removed : {"draft", "balanced"}) {
      m["quality"] = removed;
      const t::RunResult r = attempt(m);
      CHECK(r.exit_code == code(ExitCode::invalid_input));
      CHECK_THAT(r.err, Catch::Contains("scene.json: reading the manifest: quality: '" + removed + "' is not offered") &&
                            Catch::Contains("use 'auto' or 'reference' (the same bake), or max_resolution N"));
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line
    }
  }
}

TEST_CASE("manifest values are invalid input (3), named by their field and printed as written",
          "[cli][bake][errors]") {
  t::TempDir dir;
  write_sky(dir.file("sky.exr"), 1.0);
  struct Case {
    std::string name;
    Json environment;      // merged into the one environment {"name": "sky", "path": "sky.exr"}
    Json top;              // merged into the manifest
    std::string message;   // after "scene.json: reading the manifest: "
  };
  const Json ggx = Json::array({Json{{"name", "m"}, {"model", "ggx"}, {"alpha", -1}}});
  const Json glossy = Json::array({Json{{"name", "m"}, {"model", "ggx"}, {"alpha", 0.3}, {"lmax", 2}}});
  const std::vector<Case> cases{
      {"a material parameter out of range", Json::object(), Json{{"materials", ggx}},
       "materials[0].alpha: -1 is out of range (expected 0.001 to 1)"},
      {"a degree out of range", Json{{"lmax", 99}}, Json::object(),
       "environments[0].lmax: 99 is out of range (expected 0..64)"},
      {"2^63 pixels", Json{{"max_pixels", 9223372036854775808ULL}}, Json::object(),
       "environments[0].max_pixels: 9223372036854775808 is out of range (expected 1..9223372036854775807)"},
      {"a max_error out of range", Json::object(), Json{{"degree", Json{{"max_error", 2}}}},
       "degree.max_error: 2 is out of range (expected (0, 1))"},
      {"a NUL in a path", Json{{"path", std::string("sky.exr\0.hdr", 12)}}, Json::object(),
       "environments[0].path: 'sky.exr\\x00.hdr' holds a NUL character"},
      {"layout faces with one file", Json{{"layout", "faces"}}, Json::object(),
       "environments[0].path: layout faces needs an array of six face files, or a file name holding {face}"},
      {"six files with another layout",
       Json{{"path", Json::array({"sky.exr", "sky.exr", "sky.exr", "sky.exr", "sky.exr", "sky.exr"})},
            {"layout", "latlong"}},
       Json::object(), "environments[0].layout: six face files need layout faces (or auto), not latlong"},
      {"a texture container bake does not write", Json::object(),
       Json{{"materials", glossy}, {"brdf_texture", Json{{"containers", {"exr", "png"}}}}},
       "brdf_texture.containers[1]: 'png' is not one of exr, ktx2"},
      {"a texture container twice", Json::object(),
       Json{{"materials", glossy}, {"brdf_texture", Json{{"containers", {"ktx2", "ktx2"}}}}},
       "brdf_texture.containers[1]: 'ktx2' is listed twice"},
      {"a newline in a value", Json{{"layout", "x\nshbake bake: note: forged"}}, Json::object(),
       "environments[0].layout: 'x\\nshbake bake: note: forged' is not one of"},
  };
  for (const Case& c : cases) {
    Json env{{"name", "sky"}, {"path", "sky.exr"}};
    env.update(c.environment);
    Json m = base_manifest();
    m["environments"] = Json::array({env});
    m.update(c.top);
    t::write_bytes(dir.file("scene.json"), m.dump());
    for (const bool dry : {true, false}) {
      std::vector<std::string> args{"bake", dir.file("scene.json")};
      if (dry) args.push_back("--dry-run");
      const t::RunResult r = t::run_shbake(args);
      INFO(c.name << (dry ? " (dry run)" : "") << ": " << r.err);
      CHECK(r.exit_code == code(ExitCode::invalid_input));
      CHECK_THAT(r.err, Catch::StartsWith("shbake bake: error: " + dir.file("scene.json") +
                                          ": reading the manifest: " + c.message));
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line, no "See --help"
      CHECK(r.out.empty());
      CHECK_FALSE(fs::exists(dir.file("out")));
    }
  }
}

TEST_CASE("bake --dry-run fails as the bake would for an input it cannot read, after the plan",
          "[cli][bake][errors]") {
  t::TempDir dir;
  write_sky(dir.file("sky.exr"), 1.0);
  t::write_bytes(dir.file("text.exr"), "not an image");
  Json m = base_manifest();
  m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "sky.exr"}},
                                   Json{{"name", "gone"}, {"path", "missing.exr"}},
                                   Json{{"name", "text"}, {"path", "text.exr"}}});
  write_manifest(dir.file("scene.json"), m);
  const t::RunResult real = t::run_shbake({"bake", dir.file("scene.json"), "--no-keep-going"});
  REQUIRE(real.exit_code == code(ExitCode::io));
  fs::remove_all(dir.file("out"));
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"bake", dir.file("scene.json"), "--dry-run"};
    if (json) args.push_back("--json");
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == real.exit_code);
    // The plan is printed in full first.
    if (json) {
      SHBAKE_CHECK_SCHEMA(r.out, "bake-plan.schema.json");
      CHECK(Json::parse(r.out)["items"].size() == 3);
    } else {
      CHECK_THAT(r.out, Catch::Contains("environment sky") && Catch::Contains("environment gone") &&
                            Catch::Contains("environment text"));
    }
    CHECK_THAT(r.err, Catch::Contains("shbake bake: error: environment gone: " + dir.file("missing.exr") +
                                      ": cannot open input: no such file\n"));
    CHECK_THAT(r.err, Catch::Contains("shbake bake: error: environment text: " + dir.file("text.exr")));
    CHECK_THAT(r.err, Catch::Contains("2 of 3 items would fail (first: environment gone: "));
    CHECK_FALSE(fs::exists(dir.file("out")));  // a dry run writes nothing
  }
  // Every input readable: exit 0.
  m["environments"] = Json::array({Json{{"name", "sky"}, {"path", "sky.exr"}}});
  write_manifest(dir.file("scene.json"), m);
  CHECK(t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"}).exit_code == 0);
}

TEST_CASE("input paths outside the manifest's folder, absolute or through .., need --allow-outside",
          "[cli][bake]") {
  t::TempDir dir;
  fs::create_directories(dir.file("maps"));
  fs::create_directories(dir.file("scene/sub"));
  write_sky(dir.file("maps/sky.exr"), 1.0);
  const std::string absolute = fs::absolute(dir.path() / "maps" / "sky.exr").string();
  // The same file three ways; without the flag every `..` is refused, as in the output folder.
  for (const std::string& path : {absolute, std::string("../maps/sky.exr"), std::string("sub/../../maps/sky.exr")}) {
    Json m = base_manifest();
    m["environments"] = Json::array({Json{{"name", "sky"}, {"path", path}}});
    t::write_bytes(dir.file("scene/scene.json"), m.dump());
    const t::RunResult refused = t::run_shbake({"bake", dir.file("scene/scene.json"), "--dry-run"});
    INFO(path << ": " << refused.err);
    CHECK(refused.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(refused.err, Catch::Contains("environments[0].path: '" + path + "'") &&
                                Catch::Contains("--allow-outside permits it"));
    const t::RunResult r = t::run_shbake({"bake", dir.file("scene/scene.json"), "--allow-outside"});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(dir.file("scene/out/sky.radiance.json")));
    fs::remove_all(dir.file("scene/out"));
  }
}

TEST_CASE("bake --allow-outside writes to an output folder outside the manifest's folder, never through file links",
          "[cli][bake]") {
  t::TempDir dir;
  fs::create_directory(dir.file("scene"));
  fs::copy_file(sample_map(), dir.file("scene/studio.exr"));
  // What `shbake project` writes for the same map and lmax: the bake must write the same.
  const t::RunResult single = t::run_shbake({"project", dir.file("scene/studio.exr"), "-o", dir.file("single.json")});
  REQUIRE(single.exit_code == 0);
  const std::string expected = t::read_bytes(dir.file("single.json"));
  const auto bake = [&](const std::string& output, bool allow) {
    Json m = base_manifest();
    m["output"] = output;
    m["environments"] = Json::array({Json{{"name", "studio"}, {"path", "studio.exr"}}});
    t::write_bytes(dir.file("scene/scene.json"), m.dump());
    std::vector<std::string> args{"bake", dir.file("scene/scene.json")};
    if (allow) args.push_back("--allow-outside");
    return t::run_shbake(args);
  };
  SECTION("an output folder with ..") {
    CHECK(bake("../elsewhere", false).exit_code == code(ExitCode::invalid_input));
    CHECK_FALSE(fs::exists(dir.file("elsewhere")));
    const t::RunResult r = bake("../elsewhere", true);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(t::read_bytes(dir.file("elsewhere/studio.radiance.json")) == expected);
  }
  SECTION("an absolute output folder") {
    const std::string abs = fs::absolute(dir.path() / "abs" / "out").string();
    const t::RunResult refused = bake(abs, false);
    CHECK(refused.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(refused.err, Catch::Contains("absolute") && Catch::Contains("--allow-outside"));
    const t::RunResult r = bake(abs, true);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(t::read_bytes(abs + "/studio.radiance.json") == expected);
  }
  SECTION("an output folder that is a link to a folder elsewhere") {
    fs::create_directory(dir.file("cache"));
    fs::create_directory_symlink(dir.file("cache"), dir.file("scene/out"));
    CHECK(bake("out", false).exit_code == code(ExitCode::invalid_input));
    CHECK(fs::is_empty(dir.file("cache")));
    const t::RunResult r = bake("out", true);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(t::read_bytes(dir.file("cache/studio.radiance.json")) == expected);
    CHECK(fs::is_symlink(dir.file("scene/out")));
  }
  SECTION("an output file that is a link is still refused") {
    fs::create_directory(dir.file("scene/out"));
    t::write_bytes(dir.file("victim.json"), "keep");
    fs::create_symlink(dir.file("victim.json"), dir.file("scene/out/studio.radiance.json"));
    const t::RunResult r = bake("out", true);
    CHECK(r.exit_code == code(ExitCode::invalid_input));
    CHECK_THAT(r.err, Catch::Contains("studio.radiance.json") && Catch::Contains("symbolic link"));
    CHECK(t::read_bytes(dir.file("victim.json")) == "keep");
    CHECK(fs::is_symlink(dir.file("scene/out/studio.radiance.json")));
  }
}

TEST_CASE("bake refuses option mixes that make no sense, before reading the manifest", "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  const std::string m = dir.file("scene.json");
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"bake", m, "--json"}, "--json prints the plan: it needs --dry-run"},
           {{"bake", m, "--dry-run", "--depfile", dir.file("d.d")}, "--dry-run writes nothing"},
           {{"bake", m, "--dry-run", "--report", "-"}, "give --report a file"},
           {{"bake", m, "--keep-going", "--no-keep-going"}, "excludes"},
           {{"bake", m, "--progress", "sometimes"}, "'sometimes' is not one of auto|always|never"}}) {
    INFO(message);
    const t::RunResult r = t::run_shbake(args);
    CHECK(r.exit_code == code(ExitCode::usage));
    CHECK_THAT(r.err, Catch::Contains(message));
  }
  CHECK(!fs::exists(dir.file("out")));
}

TEST_CASE("bake --depfile names every output, kept or written, and every file read", "[cli][bake][depfile]") {
  t::TempDir dir;
  write_scene(dir);
  t::write_bytes(dir.file("studio.ocio"), shbake::io::builtin_config_yaml());
  Json m = Json::parse(t::read_bytes(dir.file("scene.json")));
  m["ocio_config"] = "studio.ocio";
  write_manifest(dir.file("scene.json"), m);
  const std::string d = dir.path().string();
  for (int run = 0; run < 2; ++run) {  // the second run keeps every output: the same depfile
    const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json"), "--depfile", dir.file("scene.d")});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string text = t::read_bytes(dir.file("scene.d"));
    const std::string targets = text.substr(0, text.find(": \\\n"));
    for (const std::string& f : kSceneOutputs) CHECK_THAT(targets, Catch::Contains(d + "/out/" + f));
    const std::string prerequisites = text.substr(text.find(": \\\n"));
    CHECK(prerequisites.find(d + "/scene.json") < prerequisites.find(d + "/maps/studio.exr"));
    CHECK_THAT(prerequisites, Catch::Contains(d + "/maps/sky.exr") && Catch::Contains(d + "/studio.ocio:\n"));
  }
  // The config is an input of every environment's records, as the manifest names it.
  const Json record = Json::parse(t::read_bytes(dir.file("out/.shbake/sky.radiance.json.record.json")));
  CHECK(record["inputs"][1]["path"] == "studio.ocio");
  check_output_schemas(dir.path() / "out");
}

TEST_CASE("bake --depfile refuses a map name a depfile cannot hold before baking anything",
          "[cli][bake][depfile]") {
  t::TempDir dir;
  write_scene(dir);
  fs::rename(dir.file("maps/sky.exr"), dir.file("maps/sky|1.exr"));
  Json m = Json::parse(t::read_bytes(dir.file("scene.json")));
  m["environments"][1]["path"] = "maps/sky|1.exr";
  write_manifest(dir.file("scene.json"), m);
  const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json"), "--depfile", dir.file("scene.d")});
  CHECK(r.exit_code == code(ExitCode::usage));
  CHECK_THAT(r.err, Catch::Contains("sky|1.exr") && Catch::Contains("depfile"));
  CHECK(!fs::exists(dir.file("out")));
  CHECK(!fs::exists(dir.file("scene.d")));
}

TEST_CASE("bake --progress always prints each item with an ETA, never and -q print none", "[cli][bake]") {
  t::TempDir dir;
  write_scene(dir);
  t::RunResult r = t::run_shbake({"bake", dir.file("scene.json"), "--progress", "always"});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("[1/4] environment studio") && Catch::Contains("ETA") &&
                        Catch::Contains("[4/4] rotation table x90: done"));
  r = t::run_shbake({"bake", dir.file("scene.json"), "--progress", "always"});
  CHECK_THAT(r.err, Catch::Contains("[2/4] environment sky: up to date"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bake", dir.file("scene.json"), "--progress", "never"},
        std::vector<std::string>{"bake", dir.file("scene.json")},  // auto: stderr is a pipe here
        std::vector<std::string>{"-q", "bake", dir.file("scene.json"), "--progress", "always"}}) {
    r = t::run_shbake(args);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.err, !Catch::Contains("ETA"));
  }
  check_output_schemas(dir.path() / "out");
}

TEST_CASE("two bakes of one scene at once leave only complete, valid files", "[cli][bake][concurrency]") {
  t::TempDir dir;
  write_scene(dir);
  const std::string cmd = "'" + t::shbake_exe() + "' -q bake '" + dir.file("scene.json") + "' --force";
  for (int round = 0; round < 2; ++round) {
    const t::RunResult r = t::run_program("/bin/sh", {"-c", cmd + " & a=$!; " + cmd + " & b=$!; wait $a && wait $b"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    std::set<std::string> expected(kSceneOutputs.begin(), kSceneOutputs.end());
    expected.insert(".shbake");
    CHECK(folder_entries(dir.path() / "out") == expected);  // no temporary file left behind
    CHECK(folder_entries(dir.path() / "out/.shbake").size() == kSceneOutputs.size());
    check_output_schemas(dir.path() / "out");  // every output and record complete and valid
  }
  // Both wrote the same bytes, so the records match the files: the next run skips all.
  const Json r = bake_report({}, dir);
  for (const Json& item : r["items"]) CHECK(item["status"] == "skipped");
}

TEST_CASE("bake and project --progress auto on a terminal rewrites one status line in place, for bake and project",
          "[cli][bake]") {
  // util-linux script(1) runs the command on a pseudo-terminal: stderr is a terminal.
  const auto script = t::find_tool("script", "bsdutils");
  if (!script) return;
  t::TempDir dir;
  write_scene(dir);
  const auto on_terminal = [&](const std::string& command) {
    const t::RunResult r = t::run_program(*script, {"-qec", command, "/dev/null"});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    return r.out;  // script copies the terminal's output to its stdout
  };
  const std::string exe = "'" + t::shbake_exe() + "'";
  std::string out = on_terminal(exe + " bake '" + dir.file("scene.json") + "'");
  CHECK_THAT(out, Catch::Contains("\rshbake bake: [1/4] environment studio") && Catch::Contains("ETA") &&
                      Catch::Contains("\033[K"));
  CHECK_THAT(out, Catch::Contains("\r\033[K"));  // cleared at the end
  out = on_terminal(exe + " project '" + dir.file("maps/studio.exr") + "' -o '" + dir.file("p.json") + "'");
  CHECK_THAT(out, Catch::Contains("100% done"));
  out = on_terminal(exe + " project '" + dir.file("maps/studio.exr") + "' -o '" + dir.file("p.json") +
                    "' --progress never");
  CHECK_THAT(out, !Catch::Contains("done"));
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("p.json")), "sh-coefficients.schema.json");
  check_output_schemas(dir.path() / "out");
}

namespace {

// Every path below `dir` (folders included), to see that a refused bake created nothing.
std::set<std::string> all_paths(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

void plant_map(const t::TempDir& dir, const std::string& name) {
  fs::create_directories((dir.path() / name).parent_path());
  fs::copy_file(sample_map(), dir.file(name));
}

}  // namespace

TEST_CASE("bake refuses, before the first item, outputs and records that are inputs or one another",
          "[cli][bake][output-safety]") {
  struct Case {
    std::string name;
    int exit;
    // Plants files and edits the manifest (environment "studio", maps/studio.exr, target
    // unity, output "out"); returns the expected message. May add arguments.
    std::function<std::string(const t::TempDir&, Json&, std::vector<std::string>&)> setup;
    std::string manifest = "scene.json";
  };
  const auto env = [](const std::string& name, const std::string& path) {
    return Json{{"name", name}, {"path", path}, {"targets", {"unity"}}};
  };
  const std::vector<Case> cases{
      {"a map is its own record (written last, it would replace the map)", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         const std::string rec = "out/.shbake/studio.radiance.json.record.json";
         plant_map(d, rec);
         m["environments"][0]["path"] = rec;
         return "the record of environment studio " + d.file(rec) + ": is the same file as the input " + d.file(rec) +
                " (a map of environment studio); refusing to overwrite an input";
       }},
      {"a map is another environment's output", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         plant_map(d, "out/studio.radiance.json");
         m["environments"].push_back(env("b", "out/studio.radiance.json"));
         return "the output of environment studio " + d.file("out/studio.radiance.json") +
                ": is the same file as the input " + d.file("out/studio.radiance.json") + " (a map of environment b)";
       }},
      {"a map is a BRDF texture of the bake", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         plant_map(d, "out/floor.brdf.exr");
         m["brdf_texture"] = Json{{"resolution", 4}};
         m["materials"] = Json::array({ggx_material()});
         m["environments"].push_back(env("b", "out/floor.brdf.exr"));
         return "the output of material floor " + d.file("out/floor.brdf.exr") + ": is the same file as the input " +
                d.file("out/floor.brdf.exr") + " (a map of environment b)";
       }},
      {"the OCIO config is an engine target", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         fs::create_directory(d.file("out"));
         t::write_bytes(d.file("out/studio.unity.json"), shbake::io::builtin_config_yaml());
         m["ocio_config"] = "out/studio.unity.json";
         return "the output of environment studio " + d.file("out/studio.unity.json") +
                ": is the same file as the input " + d.file("out/studio.unity.json") +
                " (the OCIO config of environment studio)";
       }},
      {"a MERL table is a rotation table's sidecar", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         fs::create_directory(d.file("out"));
         t::write_bytes(d.file("out/rotation-x90.bin"), t::merl_bytes(30, 30, 60, t::make_merl_values(30, 30, 60)));
         m["brdf_texture"] = Json{{"resolution", 4}};
         m["materials"] = Json::array({Json{{"name", "m"}, {"model", "measured"}, {"merl", "out/rotation-x90.bin"},
                                            {"lmax", 2}}});
         m["rotation_tables"] = Json::array({Json{{"kind", "x90"}}});
         return "the output of rotation table x90 " + d.file("out/rotation-x90.bin") +
                ": is the same file as the input " + d.file("out/rotation-x90.bin") + " (the MERL file of material m)";
       }},
      {"the manifest is an output", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json& m, std::vector<std::string>&) {
         m["output"] = ".";
         return "the output of environment studio " + d.file("studio.radiance.json") +
                ": is the same file as the input " + d.file("studio.radiance.json") + ";";
       },
       "studio.radiance.json"},
      {"an output is a hard link to a map", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json&, std::vector<std::string>&) {
         fs::create_directory(d.file("out"));
         fs::create_hard_link(d.file("maps/studio.exr"), d.file("out/studio.irradiance.json"));
         return "the output of environment studio " + d.file("out/studio.irradiance.json") +
                ": is the same file as the input " + d.file("maps/studio.exr") + " (a map of environment studio)";
       }},
      {"two outputs are one file", code(ExitCode::invalid_input),
       [&](const t::TempDir& d, Json&, std::vector<std::string>&) {
         fs::create_directory(d.file("out"));
         t::write_bytes(d.file("out/studio.radiance.json"), "{}");
         fs::create_hard_link(d.file("out/studio.radiance.json"), d.file("out/studio.irradiance.json"));
         return "the output of environment studio " + d.file("out/studio.irradiance.json") +
                ": is the same file as the output of environment studio " + d.file("out/studio.radiance.json") +
                "; two outputs of one run cannot share a file";
       }},
      {"--report is an output", code(ExitCode::usage),
       [&](const t::TempDir& d, Json&, std::vector<std::string>& args) {
         args = {"--report", d.file("out/studio.unity.json")};
         return "the output of environment studio " + d.file("out/studio.unity.json") + ": is the same file as --report " +
                d.file("out/studio.unity.json");
       }},
      {"--depfile is a record", code(ExitCode::usage),
       [&](const t::TempDir& d, Json&, std::vector<std::string>& args) {
         const std::string rec = d.file("out/.shbake/studio.unity.json.record.json");
         args = {"--depfile", rec};
         return "the record of environment studio " + rec + ": is the same file as --depfile " + rec;
       }},
      {"--report is a map", code(ExitCode::usage),
       [&](const t::TempDir& d, Json&, std::vector<std::string>& args) {
         args = {"--report", d.file("maps/studio.exr")};
         return "--report " + d.file("maps/studio.exr") + ": is the same file as the input " + d.file("maps/studio.exr") +
                " (a map of environment studio)";
       }},
      {"--depfile is the manifest", code(ExitCode::usage),
       [&](const t::TempDir& d, Json&, std::vector<std::string>& args) {
         args = {"--depfile", d.file("scene.json")};
         return "--depfile " + d.file("scene.json") + ": is the same file as the input " + d.file("scene.json");
       }},
      {"--report is --depfile", code(ExitCode::usage),
       [&](const t::TempDir& d, Json&, std::vector<std::string>& args) {
         args = {"--depfile", d.file("scene.d"), "--report", d.file("scene.d")};
         return "--report " + d.file("scene.d") + ": is the same file as --depfile " + d.file("scene.d");
       }},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    t::TempDir dir;
    fs::create_directory(dir.file("maps"));
    fs::copy_file(sample_map(), dir.file("maps/studio.exr"));
    Json m = base_manifest();
    m["environments"] = Json::array({env("studio", "maps/studio.exr")});
    std::vector<std::string> args{"bake", dir.file(c.manifest)};
    std::vector<std::string> extra;
    const std::string message = c.setup(dir, m, extra);
    args.insert(args.end(), extra.begin(), extra.end());
    write_manifest(dir.file(c.manifest), m);
    const auto files = t::snapshot(dir.path());
    const auto paths = all_paths(dir.path());
    const t::RunResult r = t::run_shbake(args);
    INFO(r.err);
    CHECK(r.exit_code == c.exit);
    CHECK_THAT(r.err, Catch::Contains("shbake bake: error: " + message));
    CHECK(t::snapshot(dir.path()) == files);
    CHECK(all_paths(dir.path()) == paths);  // not even the output or record folder
    // A dry run (which takes no depfile) prints the plan, then fails as the bake would.
    if (std::find(extra.begin(), extra.end(), "--depfile") == extra.end()) {
      std::vector<std::string> dry = args;
      dry.insert(dry.begin() + 2, "--dry-run");
      const t::RunResult d = t::run_shbake(dry);
      INFO(d.err);
      CHECK(d.exit_code == c.exit);
      CHECK_THAT(d.err, Catch::Contains("shbake bake: error: " + message));
      CHECK_THAT(d.out, Catch::Contains("studio"));
      CHECK(t::snapshot(dir.path()) == files);
    }
  }
}

TEST_CASE("stale temporaries of a killed run change neither the next bake nor what is up to date",
          "[cli][bake][output-safety]") {
  t::TempDir dir;
  write_scene(dir);
  const std::vector<std::string> args{"bake", dir.file("scene.json"), "--depfile", dir.file("scene.d"),
                                      "--report", dir.file("report.json")};
  REQUIRE(t::run_shbake(args).exit_code == 0);
  const std::string depfile = t::read_bytes(dir.file("scene.d"));
  // What a run killed outright while writing leaves beside each output and each record
  // (under this version's names and those of earlier ones): the first half of a file.
  std::vector<std::string> stale;
  for (const std::string& f : kSceneOutputs) {
    const std::string bytes = t::read_bytes(dir.file("out/" + f));
    for (const std::string& name : {"out/." + f + ".tmp-AbC123.part", "out/." + f + ".tmp-XyZ789",
                                    "out/.shbake/." + f + ".record.json.tmp-QwE456.part"}) {
      t::write_bytes(dir.file(name), bytes.substr(0, bytes.size() / 2));
      stale.push_back(name);
    }
  }
  auto before = t::snapshot(dir.path());
  before.erase("report.json");
  const Json plan = dry_run_json(dir.file("scene.json"));
  for (const Json& item : plan["items"]) CHECK(item["up_to_date"] == true);

  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Json report = Json::parse(t::read_bytes(dir.file("report.json")));
  CHECK(statuses(report) == std::vector<std::string>{"environment studio skipped", "environment sky skipped",
                                                     "material floor skipped", "rotation table x90 skipped"});
  CHECK(report["outputs"].size() == kSceneOutputs.size());
  for (const Json& o : report["outputs"]) CHECK(o["path"].get<std::string>().find(".tmp-") == std::string::npos);
  CHECK(t::read_bytes(dir.file("scene.d")) == depfile);
  auto after = t::snapshot(dir.path());
  after.erase("report.json");
  CHECK(after == before);  // outputs, records and the stale files as they were

  // No reader takes a stale temporary for the output beside it.
  const t::RunResult read = t::run_shbake({"irradiance", dir.file(stale.front()), "-o", dir.file("e.json")});
  CHECK(read.exit_code == code(ExitCode::io));
  CHECK_THAT(read.err, Catch::Contains(dir.file(stale.front()) + ": cannot open input: is the temporary file of an "
                                                                 "unfinished write"));
  CHECK_FALSE(fs::exists(dir.file("e.json")));
}

}  // namespace t_cli_bake_cli_test
