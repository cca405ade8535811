// SPDX-License-Identifier: MIT
// Irradiance budgets in scene manifests (`max_irradiance_error`, `error_metric`): the
// environment's irradiance output is the representation `shbake irradiance
// --max-irradiance-error` writes for the same map and options, byte for byte; the plan and
// the record explain the choice; no representation within the budget fails the environment
// with exit 5 and writes none of its files; a budget change rebakes; refused combinations.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "core/constants.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_bake_budget_cli_test {

namespace t = shbake::test;
namespace fs = std::filesystem;
using Json = nlohmann::json;
using shbake::Vec3;
using shbake::cli::ExitCode;

namespace {

int code(ExitCode c) { return static_cast<int>(c); }

// maps/sky.exr: a smooth sky, brighter towards +y; maps/sun.exr: a sky of 1 above the
// horizon, 0.05 below, and a 1e5 sun of a few texels at 30 degrees elevation.
void write_maps(const t::TempDir& dir) {
  fs::create_directories(dir.path() / "maps");
  t::write_image(dir.file("maps/sky.exr"), 64, 32, t::render_latlong(64, 32, [](Vec3 d) {
                   return t::Rgb{1.5 + d.y, 1.0 + 0.5 * d.x, 0.8 + 0.3 * d.z};
                 }));
  const Vec3 sun{std::cos(shbake::kPi / 6), std::sin(shbake::kPi / 6), 0.0};
  t::write_image(dir.file("maps/sun.exr"), 256, 128, t::render_latlong(256, 128, [sun](Vec3 d) {
                   const double v = dot(d, sun) > 0.9995 ? 1e5 : (d.y > 0 ? 1.0 : 0.05);
                   return t::Rgb{v, 0.9 * v, 0.8 * v};
                 }));
}

Json manifest(const Json& environments, const Json& defaults = Json::object()) {
  Json m{{"format", "shbake.manifest"}, {"schema_version", 1}, {"output", "out"}, {"environments", environments}};
  if (!defaults.empty()) m["defaults"] = defaults;
  return m;
}

void write_manifest(const t::TempDir& dir, const Json& m) {
  const std::string text = m.dump(2);
  SHBAKE_CHECK_SCHEMA(text, "manifest.schema.json");
  t::write_bytes(dir.file("scene.json"), text);
}

t::RunResult bake(const t::TempDir& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"bake", dir.file("scene.json"), "--report", dir.file("report.json")};
  args.insert(args.end(), extra.begin(), extra.end());
  return t::run_shbake(args);
}

std::vector<std::string> statuses(const t::TempDir& dir) {
  std::vector<std::string> s;
  const Json report = Json::parse(t::read_bytes(dir.file("report.json")));
  for (const Json& i : report["items"]) {
    s.push_back(i["name"].get<std::string>() + " " + i["status"].get<std::string>());
  }
  return s;
}

Json dry_run(const t::TempDir& dir) {
  const t::RunResult r = t::run_shbake({"bake", dir.file("scene.json"), "--dry-run", "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "bake-plan.schema.json");
  return Json::parse(r.out);
}

// What `shbake irradiance` writes for the map as the manifest names it, run in the
// manifest's folder (so the source path reads the same).
std::string cli_representation(const t::TempDir& dir, const std::vector<std::string>& args) {
  std::vector<std::string> all{"irradiance"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"-o", "-"});
  t::RunOptions in_folder;
  in_folder.cwd = dir.path().string();
  const t::RunResult r = t::run_shbake(all, in_folder);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return r.out;
}

std::set<std::string> entries(const fs::path& p) {
  std::set<std::string> out;
  if (!fs::exists(p)) return out;
  for (const auto& e : fs::directory_iterator(p)) out.insert(e.path().filename().string());
  return out;
}

}  // namespace

TEST_CASE("bake: a manifest irradiance budget writes the representation irradiance --max-irradiance-error writes",
          "[cli][bake][budget]") {
  t::TempDir dir;
  write_maps(dir);
  // Scene-wide 0.05 for sky; sun overrides it with its own budget and metric and raises its
  // candidates to l3.
  write_manifest(dir, manifest(Json::array({Json{{"name", "sky"}, {"path", "maps/sky.exr"}},
                                            Json{{"name", "sun"},
                                                 {"path", "maps/sun.exr"},
                                                 {"max_irradiance_error", 0.2},
                                                 {"error_metric", "rms-relative"},
                                                 {"lmax", 3}}}),
                               Json{{"max_irradiance_error", 0.05}}));
  // The plan says the choice is made at bake time: the map has not been measured.
  const Json before = dry_run(dir);
  const Json& planned = before["items"][0]["irradiance_budget"];
  CHECK(planned["max_irradiance_error"] == 0.05);
  CHECK(planned["error_metric"] == "max-over-peak");
  CHECK_THAT(planned["choice"].get<std::string>(), Catch::Contains("when the environment is baked"));
  CHECK_FALSE(planned.contains("representation"));
  CHECK(before["items"][1]["irradiance_budget"]["error_metric"] == "rms-relative");

  const t::RunResult r = bake(dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("environment sky: irradiance as "));
  const std::string sky = t::read_bytes(dir.file("out/sky.irradiance.json"));
  const std::string sun = t::read_bytes(dir.file("out/sun.irradiance.json"));
  SHBAKE_CHECK_SCHEMA(sky, "irradiance-representation.schema.json");
  SHBAKE_CHECK_SCHEMA(sun, "irradiance-representation.schema.json");
  CHECK(sky == cli_representation(dir, {"maps/sky.exr", "--max-irradiance-error", "0.05"}));
  CHECK(sun == cli_representation(dir, {"maps/sun.exr", "--max-irradiance-error", "0.2", "--error-metric",
                                        "rms-relative", "--lmax", "3"}));
  // The sun's candidates reach l3 (its lmax), the sky's stop at l2.
  const Json sun_file = Json::parse(sun), file = Json::parse(sky);
  std::set<std::string> sun_candidates, sky_candidates;
  for (const Json& c : sun_file["choice"]["candidates"]) sun_candidates.insert(c["name"].get<std::string>());
  for (const Json& c : file["choice"]["candidates"]) sky_candidates.insert(c["name"].get<std::string>());
  CHECK(sun_candidates.count("l3") == 1);
  CHECK(sky_candidates.count("l3") == 0);

  // The record keeps the choice; the plan of the up-to-date output explains it from there:
  // the representation, its floats and error, and every candidate of no more floats with
  // its error (above the budget, or as many floats and more error), as the file lists them.
  const std::string record = t::read_bytes(dir.file("out/.shbake/sky.irradiance.json.record.json"));
  SHBAKE_CHECK_SCHEMA(record, "bake-record.schema.json");
  CHECK(Json::parse(record)["representation_choice"]["representation"] == file["representation"]);
  const Json after = dry_run(dir);
  REQUIRE(after["items"][0]["up_to_date"] == true);
  const Json& chosen = after["items"][0]["irradiance_budget"];
  CHECK(chosen["representation"] == file["representation"]);
  CHECK(chosen["floats"] == file["floats"]);
  CHECK(chosen["error"] == file["choice"]["error"]);
  std::multiset<std::string> expected, listed;
  for (const Json& c : file["choice"]["candidates"]) {
    if (c["name"] == file["representation"] || c["floats"].get<int>() > file["floats"].get<int>()) continue;
    expected.insert(c["name"].get<std::string>());
    const bool over = c["max_over_peak"].get<double>() > 0.05;
    CHECK((over || c["floats"] == file["floats"]));
  }
  for (const Json& c : chosen["rejected"]) listed.insert(c["representation"].get<std::string>());
  CHECK(listed == expected);
  CHECK_FALSE(expected.empty());  // l0 at least costs fewer floats than any choice but l0
  const t::RunResult text = t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"});
  CHECK_THAT(text.out, Catch::Contains("irradiance budget: max-over-peak error <= 0.05"));
  CHECK_THAT(text.out, Catch::Contains("the last bake chose " + file["representation"].get<std::string>()));
}

TEST_CASE("bake: a budget with engine targets writes what irradiance --max-irradiance-error --target writes",
          "[cli][bake][budget][targets]") {
  t::TempDir dir;
  write_maps(dir);
  write_manifest(dir, manifest(Json::array({Json{{"name", "sun"}, {"path", "maps/sun.exr"}, {"lmax", 4},
                                                 {"targets", {"three", "unity"}}}}),
                               Json{{"max_irradiance_error", 0.1}}));
  const t::RunResult r = bake(dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // The candidates are the SH forms both targets hold (l0 .. l2 with their modifiers and
  // +sun), whatever the environment's lmax: the CLI's choice with the same targets.
  const std::string native = t::read_bytes(dir.file("out/sun.irradiance.json"));
  t::RunOptions in_folder;
  in_folder.cwd = dir.path().string();
  const t::RunResult cli = t::run_shbake({"irradiance", "maps/sun.exr", "--max-irradiance-error", "0.1", "--target",
                                          "three,unity", "-o", "cli.{target}.json", "--native-output", "cli.json"},
                                         in_folder);
  INFO(cli.err);
  REQUIRE(cli.exit_code == 0);
  CHECK(native == t::read_bytes(dir.file("cli.json")));
  const Json file = Json::parse(native);
  for (const Json& c : file["choice"]["candidates"]) {
    const std::string name = c["name"];
    INFO(name);
    CHECK((name.size() >= 2 && name[0] == 'l' && name[1] >= '0' && name[1] <= '2'));
  }
  for (const char* target : {"three", "unity"}) {
    INFO(target);
    const std::string got = t::read_bytes(dir.file(std::string("out/sun.") + target + ".json"));
    SHBAKE_CHECK_SCHEMA(got, "irradiance-targets.schema.json");
    CHECK(got == t::read_bytes(dir.file(std::string("cli.") + target + ".json")));
  }
}

TEST_CASE("bake: an environment without a budget keeps the SH irradiance file beside one with a budget",
          "[cli][bake][budget]") {
  t::TempDir dir;
  write_maps(dir);
  write_manifest(dir, manifest(Json::array({Json{{"name", "sky"}, {"path", "maps/sky.exr"}, {"max_irradiance_error", 0.1}},
                                            Json{{"name", "plain"}, {"path", "maps/sky.exr"}}})));
  const t::RunResult r = bake(dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(Json::parse(t::read_bytes(dir.file("out/sky.irradiance.json")))["format"] == "shbake.irradiance-representation");
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("out/plain.irradiance.json")), "irradiance.schema.json");
}

TEST_CASE("bake: no representation within the budget fails the environment with exit 5, writing none of its files",
          "[cli][bake][budget]") {
  t::TempDir dir;
  write_maps(dir);
  write_manifest(dir, manifest(Json::array({Json{{"name", "sun"}, {"path", "maps/sun.exr"}, {"max_irradiance_error", 1e-6}},
                                            Json{{"name", "sky"}, {"path", "maps/sky.exr"}}})));
  const t::RunResult r = bake(dir);
  CHECK(r.exit_code == code(ExitCode::limit));
  // The best error reached and its representation, independently: the lowest max-over-peak
  // of the comparison table of the same map.
  t::RunOptions in_folder;
  in_folder.cwd = dir.path().string();
  const t::RunResult table =
      t::run_shbake({"irradiance", "maps/sun.exr", "--representations", "-o", dir.file("table.json")}, in_folder);
  REQUIRE(table.exit_code == 0);
  const Json rows = Json::parse(t::read_bytes(dir.file("table.json")))["representations"];
  const auto best = std::min_element(rows.begin(), rows.end(), [](const Json& a, const Json& b) {
    return a["max_over_peak"].get<double>() < b["max_over_peak"].get<double>();
  });
  char figure[32];
  std::snprintf(figure, sizeof figure, "%.3g", (*best)["max_over_peak"].get<double>());
  INFO(r.err);
  CHECK_THAT(r.err, Catch::Contains("environment sun: maps/sun.exr: no representation meets the irradiance error "
                                    "budget 1e-06 (max-over-peak); the best reached is " +
                                    std::string(figure) + ", by " + (*best)["name"].get<std::string>()));
  // Nothing of sun's, not even its radiance file or a record; sky (no budget) is baked.
  CHECK(statuses(dir) == std::vector<std::string>{"environment sun failed", "environment sky ok"});
  CHECK(entries(dir.path() / "out") ==
        std::set<std::string>{".shbake", "sky.radiance.json", "sky.irradiance.json"});
  CHECK(entries(dir.path() / "out/.shbake") ==
        std::set<std::string>{"sky.radiance.json.record.json", "sky.irradiance.json.record.json"});
}

TEST_CASE("bake: a budget change rebakes the environment, the same budget stated elsewhere does not",
          "[cli][bake][budget]") {
  t::TempDir dir;
  write_maps(dir);
  const Json sky{{"name", "sky"}, {"path", "maps/sky.exr"}};
  write_manifest(dir, manifest(Json::array({sky}), Json{{"max_irradiance_error", 0.05}}));
  REQUIRE(bake(dir).exit_code == 0);
  REQUIRE(bake(dir).exit_code == 0);
  CHECK(statuses(dir) == std::vector<std::string>{"environment sky skipped"});
  // The same budget on the environment instead of the defaults: the same options.
  Json own = sky;
  own["max_irradiance_error"] = 0.05;
  write_manifest(dir, manifest(Json::array({own})));
  REQUIRE(bake(dir).exit_code == 0);
  CHECK(statuses(dir) == std::vector<std::string>{"environment sky skipped"});
  // Another budget, another metric: each rebakes, and the plan says why first.
  for (const auto& [key, value] : std::vector<std::pair<std::string, Json>>{{"max_irradiance_error", 0.1},
                                                                             {"error_metric", "rms-relative"}}) {
    INFO(key);
    own[key] = value;
    write_manifest(dir, manifest(Json::array({own})));
    const Json plan = dry_run(dir);
    CHECK(plan["items"][0]["up_to_date"] == false);
    CHECK_THAT(plan["items"][0]["state"].get<std::string>(), Catch::Contains("options changed"));
    REQUIRE(bake(dir).exit_code == 0);
    CHECK(statuses(dir) == std::vector<std::string>{"environment sky ok"});
  }
  // Removing the budget rebakes the SH irradiance file.
  write_manifest(dir, manifest(Json::array({sky})));
  REQUIRE(bake(dir).exit_code == 0);
  SHBAKE_CHECK_SCHEMA(t::read_bytes(dir.file("out/sky.irradiance.json")), "irradiance.schema.json");
}

TEST_CASE("bake refuses budgets it cannot honour before anything is read, naming the manifest key",
          "[cli][bake][budget]") {
  t::TempDir dir;
  write_maps(dir);
  struct Case {
    Json environment;
    Json defaults;
    int exit;
    std::string message;
  };
  const Json sky{{"name", "sky"}, {"path", "maps/sky.exr"}};
  auto with = [&](Json e, const Json& extra) {
    for (auto it = extra.begin(); it != extra.end(); ++it) e[it.key()] = it.value();
    return e;
  };
  const std::vector<Case> cases{
      {with(sky, {{"error_metric", "max-relative"}}), Json::object(), code(ExitCode::invalid_input),
       "environments[0].error_metric: applies with max_irradiance_error"},
      {sky, Json{{"error_metric", "max-relative"}}, code(ExitCode::invalid_input),
       "defaults.error_metric: applies with max_irradiance_error, which no environment has"},
      {with(sky, {{"max_irradiance_error", 0.05}, {"rotation", {"zyz-deg:90,0,0"}}}), Json::object(), code(ExitCode::unsupported),
       "environments[0].rotation: an irradiance budget"},
  };
  for (const Case& c : cases) {
    INFO(c.message);
    write_manifest(dir, manifest(Json::array({c.environment}), c.defaults));
    for (const bool dry : {true, false}) {
      const t::RunResult r = dry ? t::run_shbake({"bake", dir.file("scene.json"), "--dry-run"}) : bake(dir);
      CHECK(r.exit_code == c.exit);
      CHECK_THAT(r.err, Catch::Contains(c.message));
    }
    CHECK_FALSE(fs::exists(dir.path() / "out"));
  }
  // Names and ranges the schema also states.
  Json bad = with(sky, {{"max_irradiance_error", 0.05}, {"error_metric", "worst"}});
  t::write_bytes(dir.file("scene.json"), manifest(Json::array({bad})).dump());
  t::RunResult r = bake(dir);
  CHECK(r.exit_code == code(ExitCode::invalid_input));
  CHECK_THAT(r.err, Catch::Contains("environments[0].error_metric: 'worst' is not one of max-over-peak, max-relative, "
                                    "rms-relative"));
  bad = with(sky, {{"max_irradiance_error", 0}});
  t::write_bytes(dir.file("scene.json"), manifest(Json::array({bad})).dump());
  r = bake(dir);
  CHECK(r.exit_code == code(ExitCode::invalid_input));
  CHECK_THAT(r.err, Catch::Contains("environments[0].max_irradiance_error: 0 is out of range"));
}

}  // namespace t_cli_bake_budget_cli_test
