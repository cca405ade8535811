// SPDX-License-Identifier: MIT
// `shbake irradiance --representation / --representations / --max-irradiance-error` on a
// synthetic sky with a sun: the files validate against their schemas, the budget choice is
// the cheapest meeting it, and its recorded error is confirmed against an independent
// brute-force irradiance (the long-double texel loop of tests/support/sphere.h) evaluated
// at the same normals from the numbers in the file.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "cli/exit_codes.h"
#include "sh/representation.h"
#include "sh/sphere_samples.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_cli_representations_cli_test {

namespace t = shbake::test;
using nlohmann::json;
using shbake::Vec3;
using shbake::cli::ExitCode;

namespace {

constexpr int kW = 256, kH = 128;

// A sky over a ground, and a sun of 1 degree radius carrying about a quarter of the flux:
// at 5 % only the sun-extracted l2 is good enough (l1+sun reaches 7 %, plain l2 23 %).
std::vector<float> sky_with_sun() {
  const Vec3 sun = shbake::normalize(Vec3{-0.4, 0.2, 0.7});
  const double cos_radius = std::cos(1.0 * 3.14159265358979 / 180);
  return t::render_latlong(kW, kH, [&](Vec3 d) {
    if (shbake::dot(d, sun) >= cos_radius) return t::Rgb{2e3, 1.9e3, 1.6e3};
    const double v = d.z > 0 ? 0.8 + 0.2 * d.y : 0.3;
    return t::Rgb{0.7 * v, 0.8 * v, v};
  });
}

std::array<double, 3> rgb(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

// The representation as the file holds it (the numbers an engine would load).
shbake::sh::IrradianceRepresentation from_file(const json& f) {
  shbake::sh::IrradianceRepresentation r;
  r.spec = shbake::sh::parse_representation(f["representation"].get<std::string>());
  r.channels = 3;
  if (f.contains("coefficients")) {
    r.coeffs = shbake::sh::ShCoeffs(f["lmax"].get<int>(), 3);
    for (int i = 0; i < r.coeffs.size(); ++i) {
      const auto v = rgb(f["coefficients"][static_cast<std::size_t>(i)]);
      for (int c = 0; c < 3; ++c) r.coeffs(i, c) = v[static_cast<std::size_t>(c)];
    }
  }
  if (f.contains("zh3")) {
    const auto a = rgb(f["zh3"]["axis"]);
    r.axis = {a[0], a[1], a[2]};
    const auto z = rgb(f["zh3"]["zonal"]);
    r.zonal = {z[0], z[1], z[2]};
  }
  if (f.contains("ambient_cube")) {
    r.cube.channels = 3;
    for (const auto& colour : f["ambient_cube"]["colours"]) {
      for (double v : rgb(colour)) r.cube.colours.push_back(v);
    }
  }
  for (const auto& l : f["lights"]) {
    const auto d = rgb(l["direction"]);
    const auto e = rgb(l["irradiance"]);
    r.lights.push_back({{d[0], d[1], d[2]}, {e[0], e[1], e[2]}});
  }
  return r;
}

}  // namespace

TEST_CASE("irradiance --max-irradiance-error picks and records the cheapest representation meeting the budget",
          "[cli][representation]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  const std::vector<float> pixels = sky_with_sun();
  t::write_image(map, kW, kH, pixels);

  const std::string table = dir.file("table.json");
  const t::RunResult all = t::run_shbake({"irradiance", map, "-o", table, "--representations", "--lmax", "3"});
  INFO(all.err);
  REQUIRE(all.exit_code == 0);
  const std::string table_text = t::read_bytes(table);
  SHBAKE_CHECK_SCHEMA(table_text, "irradiance-representations.schema.json");
  const json report = json::parse(table_text);
  const auto& rows = report["representations"];
  REQUIRE(rows.size() >= 20u);  // 14 without the sun, their +sun forms but the windows
  for (const auto& row : rows) CHECK(all.out.find(row["name"].get<std::string>() + " ") != std::string::npos);

  const double budget = 0.05;
  const std::string out = dir.file("sky.json");
  const t::RunResult pick = t::run_shbake({"irradiance", map, "--max-irradiance-error", "0.05", "-o", out, "--lmax", "3"});
  INFO(pick.err);
  REQUIRE(pick.exit_code == 0);
  const std::string text = t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, "irradiance-representation.schema.json");
  const json f = json::parse(text);
  const std::string chosen = f["representation"];
  const double recorded = f["error"]["worst"];  // max_relative, checked by brute force below
  CHECK(f["choice"]["budget"].get<double>() == budget);
  // The cheapest meeting the budget by the default metric (max_over_peak), by the table's
  // own figures.
  const auto fewest_by = [&](const char* metric) {
    int fewest = 1 << 30;
    for (const auto& row : rows) {
      if (row[metric].get<double>() <= budget) fewest = std::min(fewest, row["floats"].get<int>());
    }
    return fewest;
  };
  const int fewest_peak = fewest_by("max_over_peak");
  CHECK(f["floats"].get<int>() == fewest_peak);
  CHECK(pick.err.find("chose " + chosen) != std::string::npos);
  CHECK(f["choice"]["metric"].get<std::string>().rfind("max-over-peak:", 0) == 0);
  CHECK(f["choice"]["error"].get<double>() <= budget);
  double worst_peak = 0;
  for (const auto& v : f["error"]["max_over_peak"]) worst_peak = std::max(worst_peak, v.get<double>());
  CHECK(f["choice"]["error"].get<double>() == worst_peak);

  // Another metric: the fewest floats by the table's max_relative (stricter, so more floats).
  const std::string by_rel = dir.file("rel.json");
  const t::RunResult rel = t::run_shbake({"irradiance", map, "--max-irradiance-error", "0.05", "--error-metric",
                                          "max-relative", "-o", by_rel, "--lmax", "3"});
  INFO(rel.err);
  REQUIRE(rel.exit_code == 0);
  const json g = json::parse(t::read_bytes(by_rel));
  const int fewest_rel = fewest_by("max_relative");
  CHECK(g["floats"].get<int>() == fewest_rel);
  CHECK(fewest_peak < fewest_rel);
  CHECK(g["choice"]["metric"].get<std::string>().rfind("max-relative:", 0) == 0);
  CHECK(g["choice"]["error"].get<double>() == g["error"]["worst"].get<double>());

  // The recorded error against an independent brute-force irradiance at the same normals.
  const auto samples = shbake::sh::sphere_samples(f["error"]["sample_rows"].get<int>());
  const t::LatLongTexels texels(pixels, kW, kH);
  const auto rep = from_file(f);
  const double worst = t::max_relative_irradiance_error(texels, samples.dirs, [&](Vec3 n) {
    std::array<double, 3> e{};
    shbake::sh::evaluate(rep, n, e);
    return e;
  }, 1e-3);
  // The file's reference is the texel sum to within bound_relative of each denominator, and
  // its numbers are printed to round-trip: the two errors agree to that bound.
  const double bound = f["error"]["reference"]["bound_relative"];
  INFO(chosen << ": recorded " << recorded << ", brute force " << worst << ", bound " << bound);
  CHECK(std::fabs(recorded - worst) <= 2 * bound * (1 + worst) + 1e-9);
  // The budget's own figure, max |E - E_ref| / peak (a floor of 1 x peak makes every
  // denominator the peak), to the same bound.
  const double over_peak = t::max_relative_irradiance_error(texels, samples.dirs, [&](Vec3 n) {
    std::array<double, 3> e{};
    shbake::sh::evaluate(rep, n, e);
    return e;
  }, 1.0);
  const double chosen_error = f["choice"]["error"];
  INFO("max over peak: recorded " << chosen_error << ", brute force " << over_peak);
  CHECK(over_peak <= budget * (1 + 2 * bound) + 1e-9);
  CHECK(std::fabs(chosen_error - over_peak) <= 2 * bound * (1 + over_peak) + 1e-9);
}

TEST_CASE("irradiance --max-irradiance-error exits 5 naming the best error when no representation meets it",
          "[cli][representation]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, kW, kH, sky_with_sun());
  const std::string out = dir.file("never.json");
  const t::RunResult r = t::run_shbake({"irradiance", map, "--max-irradiance-error", "1e-7", "-o", out});
  CHECK(r.exit_code == static_cast<int>(ExitCode::limit));
  CHECK(r.err.find("no representation meets the irradiance error budget 1e-07") != std::string::npos);
  CHECK(r.err.find(", by ") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("irradiance --representation writes one representation and its shader, bad mixes are usage errors",
          "[cli][representation]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, kW, kH, sky_with_sun());
  const std::string out = dir.file("zh3.json");
  const t::RunResult r = t::run_shbake({"irradiance", map, "--representation", "zh3+sun", "-o", out, "--shader", "hlsl"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string text = t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, "irradiance-representation.schema.json");
  const json f = json::parse(text);
  CHECK(f["representation"] == "zh3+sun");
  CHECK(f["floats"] == 15 + 6);
  CHECK(f["lights"].size() == 1u);
  CHECK(f.count("choice") == 0);
  CHECK(t::read_bytes(dir.file("zh3.hlsl")).find("float3 shbake_irradiance(float3 n)") != std::string::npos);

  const std::string coeffs = dir.file("c.json");
  REQUIRE(t::run_shbake({"project", map, "-o", coeffs}).exit_code == 0);
  const std::vector<std::vector<std::string>> usage = {
      {"irradiance", map, "--representation", "l5-hazel", "-o", dir.file("a.json")},
      {"irradiance", map, "--representations", "--target", "three", "-o", dir.file("a.json")},
      {"irradiance", map, "--representation", "l2", "--window", "hann", "-o", dir.file("a.json")},
      {"irradiance", map, "--representations", "--max-irradiance-error", "0.1", "-o", dir.file("a.json")},
      {"irradiance", map, "--max-irradiance-error", "0", "-o", dir.file("a.json")},
      {"irradiance", map, "--representations", "--error-metric", "rms-relative", "-o", dir.file("a.json")},
      {"irradiance", coeffs, "--representation", "l1", "-o", dir.file("a.json")},
  };
  for (const auto& args : usage) {
    INFO(args[2] << " " << args[3] << " " << args[4]);
    const t::RunResult bad = t::run_shbake(args);
    CHECK(bad.exit_code == static_cast<int>(ExitCode::usage));
    CHECK_FALSE(std::filesystem::exists(dir.file("a.json")));
  }
}

namespace {

// Unity's SphericalHarmonicsL2 numbers of a target file (channel-major, 27).
std::vector<double> unity_numbers(const std::string& path) {
  return json::parse(t::read_bytes(path))["SphericalHarmonicsL2"]["coefficients"].get<std::vector<double>>();
}

}  // namespace

TEST_CASE("irradiance --representation lN --target writes the engine's numbers of that representation",
          "[cli][representation][targets]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, kW, kH, sky_with_sun());

  // l2 through the representation path gives the plain bake's engine numbers: two paths to
  // the same L_lm (the representation's E_lm = A_l L_lm divided back by A_l, then the frame
  // change, which sums up to five terms of a band): within 1e-15 of the largest number.
  const std::string plain = dir.file("plain.json"), rep = dir.file("rep.json"), native = dir.file("l2.json");
  REQUIRE(t::run_shbake({"irradiance", map, "--target", "unity", "-o", plain}).exit_code == 0);
  const t::RunResult r =
      t::run_shbake({"irradiance", map, "--representation", "l2", "--target", "unity", "-o", rep, "--native-output", native});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string text = t::read_bytes(rep);
  SHBAKE_CHECK_SCHEMA(text, "irradiance-targets.schema.json");
  const auto a = unity_numbers(plain), b = unity_numbers(rep);
  REQUIRE(a.size() == 27u);
  REQUIRE(b.size() == 27u);
  double largest = 0;
  for (const double v : a) largest = std::max(largest, std::fabs(v));
  const double tol = 1e-15 * largest;
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(std::fabs(a[i] - b[i]) <= tol);
  const json prov = json::parse(text)["shbake"];
  CHECK(prov["representation"]["name"] == "l2");
  CHECK(prov["representation"]["floats"] == 27);
  CHECK(prov["representation"]["error"] == json::parse(t::read_bytes(native))["error"]);
  CHECK(prov.count("lights") == 0);

  // l1 in a nine-coefficient format: band 2 is zero, bands 0 and 1 those of l2.
  const std::string l1 = dir.file("l1.json");
  REQUIRE(t::run_shbake({"irradiance", map, "--representation", "l1", "--target", "unity", "-o", l1}).exit_code == 0);
  const auto c = unity_numbers(l1);
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < 9; ++i) {
      const double v = c[static_cast<std::size_t>(ch * 9 + i)], full = b[static_cast<std::size_t>(ch * 9 + i)];
      if (i < 4) CHECK(std::fabs(v - full) <= tol);
      if (i >= 4) CHECK(v == 0.0);
    }
  }

  // With a sun: the target's own light form and the extraction record.
  const std::string sun = dir.file("sun.json");
  REQUIRE(t::run_shbake({"irradiance", map, "--representation", "l2+sun", "--target", "unity", "-o", sun}).exit_code == 0);
  const json s = json::parse(t::read_bytes(sun));
  SHBAKE_CHECK_SCHEMA(t::read_bytes(sun), "irradiance-targets.schema.json");
  CHECK(s["lights"].size() == 1u);
  CHECK(s["shbake"]["lights"].size() == 1u);
  CHECK(s["shbake"]["representation"]["name"] == "l2+sun");
}

TEST_CASE("irradiance --max-irradiance-error --target chooses among the lN forms the target holds",
          "[cli][representation][targets]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, kW, kH, sky_with_sun());
  const std::string table = dir.file("table.json");
  REQUIRE(t::run_shbake({"irradiance", map, "-o", table, "--representations"}).exit_code == 0);
  const json rows = json::parse(t::read_bytes(table))["representations"];
  const double budget = 0.1;
  int fewest = 1 << 30, fewest_any = 1 << 30;
  for (const auto& row : rows) {
    const std::string name = row["name"];
    const bool sh_form = name.size() >= 2 && name[0] == 'l' && name[1] >= '0' && name[1] <= '2' &&
                         (name.size() == 2 || name[2] == '+');
    if (row["max_over_peak"].get<double>() > budget) continue;
    fewest_any = std::min(fewest_any, row["floats"].get<int>());
    if (sh_form) fewest = std::min(fewest, row["floats"].get<int>());
  }
  REQUIRE(fewest < (1 << 30));

  const std::string out = dir.file("sky.{target}.json");
  const t::RunResult r = t::run_shbake({"irradiance", map, "--max-irradiance-error", "0.1", "--target", "three,babylon",
                                        "-o", out, "--shader", "glsl"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* target : {"three", "babylon"}) {
    INFO(target);
    const std::string path = dir.file(std::string("sky.") + target + ".json");
    const std::string text = t::read_bytes(path);
    SHBAKE_CHECK_SCHEMA(text, "irradiance-targets.schema.json");
    const json j = json::parse(text);
    const json& prov = std::string(target) == "three" ? j["object"]["userData"]["shbake"] : j["shbake"];
    CHECK(prov["representation"]["floats"].get<int>() == fewest);
    CHECK(prov["representation"]["choice"]["budget"].get<double>() == budget);
    CHECK(prov["representation"]["choice"]["error"].get<double>() <= budget);
    CHECK(std::filesystem::exists(dir.file(std::string("sky.") + target + ".glsl")));
  }
  INFO("cheapest over every representation: " << fewest_any << " floats, over the lN forms: " << fewest);
  CHECK(r.err.find("candidates: the ") != std::string::npos);
}

TEST_CASE("irradiance representations with --target: forms no engine holds and bad mixes are usage errors",
          "[cli][representation][targets]") {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, kW, kH, sky_with_sun());
  const std::string out = dir.file("a.json");
  const std::vector<std::vector<std::string>> usage = {
      {"irradiance", map, "--representation", "l1-hazel", "--target", "three", "-o", out},
      {"irradiance", map, "--representation", "zh3", "--target", "unity", "-o", out},
      {"irradiance", map, "--representation", "ambient-cube", "--target", "godot", "-o", out},
      {"irradiance", map, "--representation", "l3", "--target", "babylon", "-o", out},
      {"irradiance", map, "--representation", "l2", "--target", "native", "--divide-by-pi", "-o", out},
      {"irradiance", map, "--representation", "l2", "--native-output", dir.file("b.json"), "-o", out},
      {"irradiance", map, "--representation", "l2", "--target", "three", "--axes", "-x,-y,z", "-o", out},
      {"irradiance", map, "--representation", "l2", "--target", "three,unity", "-o", out},
  };
  for (const auto& args : usage) {
    INFO(args[3] << " " << args[4] << " " << args[5] << " " << args[6]);
    const t::RunResult bad = t::run_shbake(args);
    CHECK(bad.exit_code == static_cast<int>(ExitCode::usage));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const t::RunResult hazel = t::run_shbake(usage.front());
  CHECK(hazel.err.find("no engine format") != std::string::npos);
  // directx holds more bands and l0 as two (its format starts at lmax 1); --divide-by-pi is its own.
  const t::RunResult dx = t::run_shbake({"irradiance", map, "--representation", "l0", "--target", "directx",
                                         "--divide-by-pi", "-o", out});
  INFO(dx.err);
  REQUIRE(dx.exit_code == 0);
  const json d = json::parse(t::read_bytes(out));
  CHECK(d["order"] == 2);
  CHECK(d["shbake"]["kind"] == "irradiance_over_pi");
  for (int i = 1; i < 4; ++i) CHECK(d["R"][i].get<double>() == 0.0);
}

}  // namespace t_cli_representations_cli_test
