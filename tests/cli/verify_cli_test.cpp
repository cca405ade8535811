// SPDX-License-Identifier: MIT
// `shbake verify` end to end: the real binary on the bundled sample and on synthetic maps,
// its JSON against formats/verify.schema.json, --max-error and the error exits.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_verify_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

int code(ExitCode c) { return static_cast<int>(c); }

}  // namespace

TEST_CASE("verify --json is schema-valid and identical for --threads 1 and 2", "[cli][verify]") {
  t::TempDir dir;
  const std::string coeffs = dir.file("studio.sh.json"), irr = dir.file("studio.irr.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs, "--lmax", "2"}).exit_code == 0);
  REQUIRE(t::run_shbake({"irradiance", sample_map(), "-o", irr, "--divide-by-pi"}).exit_code == 0);
  for (const std::string& file : {coeffs, irr}) {
    const t::RunResult one = t::run_shbake({"verify", sample_map(), file, "--json", "--threads", "1", "--normals", "2000"});
    const t::RunResult two = t::run_shbake({"verify", sample_map(), file, "--json", "--threads", "2", "--normals", "2000"});
    INFO(one.err);
    REQUIRE(one.exit_code == 0);
    REQUIRE(two.exit_code == 0);
    CHECK(one.out == two.out);
    SHBAKE_CHECK_SCHEMA(one.out, "verify.schema.json");
    const auto j = nlohmann::json::parse(one.out);
    CHECK(j["file"]["source_matches"] == true);
    CHECK(j["map"]["layout"] == "latlong");
    CHECK(j["irradiance"]["normals"] == 2000);
    // Its own projection: nothing differs but rounding.
    for (std::size_t c = 0; c < 3; ++c) CHECK(j["projection_difference"][c].get<double>() < 1e-15);
    // lmax 2: the irradiance error is at most (3/32) of the map's flux sum L dOmega = 2 sqrt(pi)
    // L00 anywhere (docs/numerics.md#band-limit-error; the kernel gap peaks at the horizon), and
    // max / peak is below the max relative error, whose denominators are at most the peak.
    const auto sh = nlohmann::json::parse(t::read_bytes(coeffs));
    const double irr_max = j["summary"]["irradiance_max_relative"].get<double>();
    CHECK(irr_max > 1e-4);
    for (std::size_t c = 0; c < 3; ++c) {
      const double flux = 2 * std::sqrt(3.14159265358979323846) * sh["coefficients"][0][c].get<double>();
      const double worst = j["irradiance"]["max_over_peak"][c].get<double>() * j["irradiance"]["peak"][c].get<double>();
      CHECK(worst <= 3.0 / 32.0 * flux * 1.001);
      CHECK(j["irradiance"]["max_over_peak"][c].get<double>() <= j["irradiance"]["max_relative"][c].get<double>());
    }
    if (file == coeffs) {
      CHECK(j["radiance"]["rms_relative"][0].get<double>() > irr_max);
      CHECK(j.contains("radiance_minimum"));
    } else {
      CHECK_FALSE(j.contains("radiance"));
      CHECK(j["file"]["kind"] == "irradiance_over_pi");
    }
  }
}

TEST_CASE("verify prints a text table by default and writes -o atomically", "[cli][verify]") {
  t::TempDir dir;
  const std::string coeffs = dir.file("studio.sh.json"), report = dir.file("report.txt");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs, "--lmax", "1"}).exit_code == 0);
  const t::RunResult r = t::run_shbake({"verify", sample_map(), coeffs, "--normals", "500"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("radiance RMS error") != std::string::npos);
  CHECK(r.out.find("irradiance max relative") != std::string::npos);
  CHECK(r.out.find("lmax 1") != std::string::npos);
  CHECK(r.err.find("layout latlong") != std::string::npos);
  const t::RunResult to_file = t::run_shbake({"verify", sample_map(), coeffs, "--normals", "500", "-o", report});
  REQUIRE(to_file.exit_code == 0);
  CHECK(to_file.out.empty());
  CHECK(t::read_bytes(report) == r.out);
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("verify --max-error exits 7 after the report when the error is too large", "[cli][verify]") {
  t::TempDir dir;
  const std::string coeffs = dir.file("studio.sh.json"), report = dir.file("r.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs, "--lmax", "2"}).exit_code == 0);
  const t::RunResult base = t::run_shbake({"verify", sample_map(), coeffs, "--json", "--normals", "500"});
  REQUIRE(base.exit_code == 0);
  const double worst = nlohmann::json::parse(base.out)["summary"]["irradiance_max_relative"].get<double>();

  const t::RunResult pass = t::run_shbake({"verify", sample_map(), coeffs, "--json", "--normals", "500",
                                           "--max-error", std::to_string(worst * 1.01)});
  CHECK(pass.exit_code == 0);
  const t::RunResult fail = t::run_shbake({"verify", sample_map(), coeffs, "--json", "--normals", "500",
                                           "--max-error", std::to_string(worst * 0.99), "-o", report});
  CHECK(fail.exit_code == code(ExitCode::check_failed));
  CHECK(fail.err.find("exceeds --max-error") != std::string::npos);
  // The report is written all the same: CI keeps it as an artifact.
  SHBAKE_CHECK_SCHEMA(t::read_bytes(report), "verify.schema.json");
}

TEST_CASE("verify errors: exit codes, one-line messages, no report", "[cli][verify]") {
  t::TempDir dir;
  const std::string coeffs = dir.file("c.json"), report = dir.file("r.txt");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs}).exit_code == 0);
  const std::string target = dir.file("unity.json"), garbage = dir.file("garbage.json");
  REQUIRE(t::run_shbake({"irradiance", sample_map(), "-o", target, "--target", "unity"}).exit_code == 0);
  t::write_bytes(garbage, "{\"format\": \"shbake.sh-coefficients\"");
  struct Case {
    std::vector<std::string> args;
    ExitCode expected;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"verify", dir.file("missing.exr"), coeffs}, ExitCode::io, "missing.exr"},
      {{"verify", sample_map(), dir.file("missing.json")}, ExitCode::io, "missing.json"},
      {{"verify", sample_map(), garbage}, ExitCode::invalid_input, "not valid JSON"},
      {{"verify", sample_map(), target, "--target", "three"}, ExitCode::invalid_input,
       "unity.json: reading SH coefficients: the file is laid out as the unity target, not --target three"},
      {{"verify", sample_map(), target, "--target-axes", "x,y,z"}, ExitCode::usage, "records its frame as z,y,x"},
      {{"verify", sample_map(), target, "--divide-by-pi"}, ExitCode::usage, "the unity target's scale is fixed"},
      {{"verify", sample_map(), coeffs, "--target", "unity"}, ExitCode::invalid_input, "not an engine-target file"},
      {{"verify", sample_map(), coeffs, "--target-axes", "z,y,x"}, ExitCode::usage, "is shbake's native file"},
      {{"verify", sample_map(), coeffs, "--working-colorspace", "ACEScg"}, ExitCode::invalid_input,
       "--working-colorspace lin_rec709"},
      {{"verify", sample_map()}, ExitCode::usage, "INPUT"},
      {{"verify", sample_map(), coeffs, "--normals", "0"}, ExitCode::usage, "--normals"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"-o", report});
    const t::RunResult r = t::run_shbake(args);
    std::string line;
    for (const auto& a : args) line += a + " ";
    INFO(line << ": " << r.err);
    CHECK(r.exit_code == code(c.expected));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(r.out.empty());
  }
  CHECK(dir.entries().size() == 3);  // c.json, unity.json, garbage.json: no report
}

namespace {

// A sky with a sun disc (radius 3 degrees, 5000 x the sky: --extract-sun finds it), and a
// different map (other gradients, no sun, 20 times as bright: its irradiance differs from
// the first's by far more than the first's own lmax-2 error, 2.6 relative at worst).
shbake::Vec3 sun_dir() { return shbake::normalize(shbake::Vec3{0.5, 0.6, 0.62}); }
t::Rgb sky_with_sun(shbake::Vec3 d) {
  if (dot(d, sun_dir()) > std::cos(3.0 * 3.14159265358979323846 / 180)) return {5000, 4500, 3750};
  const double h = 0.5 + 0.5 * d.y;
  return {0.2 + 0.8 * h, 0.3 + 0.7 * h, 0.5 + 0.5 * h + 0.1 * d.x};
}
t::Rgb other_map(shbake::Vec3 d) { return {16 + 10 * d.x, 8 + 6 * d.z, 12 - 4 * d.y}; }

std::vector<std::string> engine_targets() {
  return {"three", "unity", "unreal", "godot", "babylon", "gltf", "filament", "directx"};
}

nlohmann::json verify_json(const std::vector<std::string>& args, int expected_exit = 0) {
  std::vector<std::string> all = {"verify"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"--json", "--normals", "1000"});
  const t::RunResult r = t::run_shbake(all);
  INFO(r.err);
  REQUIRE(r.exit_code == expected_exit);
  SHBAKE_CHECK_SCHEMA(r.out, "verify.schema.json");
  return nlohmann::json::parse(r.out);
}

double worst(const nlohmann::json& report) { return report["summary"]["irradiance_max_relative"].get<double>(); }

// A --max-error bar just above `figure` (17 significant digits: std::to_string keeps 6 decimals).
std::string bar_above(double figure, double tolerance) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", figure * (1 + tolerance) + tolerance);
  return buf;
}

// Verifying a target file gives the native file's figures: both are evaluated at the same
// base-frame normals against the same base-frame cells, and a target file differs from the
// native one only by the double rounding of its frame change and scaling (the files hold
// shortest round-trip doubles: no float32 storage). That rounding is ~1e-15 of the largest
// coefficient, so at most ~1e-14 of the peak irradiance, ~1e-11 of the relative figures,
// whose denominators are at least 1e-3 of the peak; 1e-9 is the bar.
constexpr double kSameFigures = 1e-9;

void check_same_figures(const nlohmann::json& got, const nlohmann::json& native) {
  for (const char* key : {"max_relative", "mean_relative", "max_over_peak", "peak"}) {
    for (std::size_t c = 0; c < 3; ++c) {
      INFO(key << "[" << c << "]");
      CHECK(std::fabs(got["irradiance"][key][c].get<double>() - native["irradiance"][key][c].get<double>()) <=
            kSameFigures * (std::string(key) == "peak" ? native["irradiance"]["peak"][c].get<double>() : 1.0));
    }
  }
  CHECK(got["file"]["lights"] == native["file"]["lights"]);
}

}  // namespace

TEST_CASE("verify reads every engine target's file with the native file's figures", "[cli][verify][targets]") {
  t::TempDir dir;
  const std::string map = dir.file("sun.exr"), other = dir.file("other.exr");
  t::write_image(map, 256, 128, t::render_latlong(256, 128, sky_with_sun));
  t::write_image(other, 256, 128, t::render_latlong(256, 128, other_map));
  for (const bool sun : {false, true}) {
    const std::vector<std::string> extra = sun ? std::vector<std::string>{"--extract-sun"} : std::vector<std::string>{};
    const auto bake = [&](const std::string& from, const std::vector<std::string>& target, const std::string& out) {
      std::vector<std::string> args = {"irradiance", from, "-o", out};
      args.insert(args.end(), target.begin(), target.end());
      args.insert(args.end(), extra.begin(), extra.end());
      const t::RunResult r = t::run_shbake(args);
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
    };
    const std::string native_file = dir.file("native.json");
    bake(map, {}, native_file);
    const nlohmann::json native = verify_json({map, native_file});
    CHECK(native["file"]["lights"] == (sun ? 1 : 0));
    const std::string bar = bar_above(worst(native), kSameFigures);
    for (const std::string& target : engine_targets()) {
      INFO("--target " << target << (sun ? " --extract-sun" : ""));
      const std::string file = dir.file("probe." + target);
      bake(map, {"--target", target}, file);
      const nlohmann::json got = verify_json({map, file, "--max-error", bar});
      CHECK(got["file"]["format"] == "shbake.irradiance-target");
      CHECK(got["file"]["target"] == target);
      CHECK(got["file"]["provenance"] == (target != "filament"));
      check_same_figures(got, native);
      // A file made from another map fails the same bar.
      const std::string wrong = dir.file("other." + target);
      bake(other, {"--target", target}, wrong);
      verify_json({map, wrong, "--max-error", bar}, code(ExitCode::check_failed));
    }
  }
}

TEST_CASE("verify reads target files without shbake's record in the preset or given frame", "[cli][verify][targets]") {
  t::TempDir dir;
  const std::string map = dir.file("sun.exr");
  t::write_image(map, 256, 128, t::render_latlong(256, 128, sky_with_sun));
  const std::string native_file = dir.file("native.json"), unity = dir.file("unity.json"),
                    bare = dir.file("bare.json"), sh = dir.file("sh.txt");
  REQUIRE(t::run_shbake({"irradiance", map, "-o", native_file}).exit_code == 0);
  const nlohmann::json native = verify_json({map, native_file});
  // The record stripped: read as unity in its preset frame, with a note saying so.
  REQUIRE(t::run_shbake({"irradiance", map, "-o", unity, "--target", "unity"}).exit_code == 0);
  nlohmann::json j = nlohmann::json::parse(t::read_bytes(unity));
  j.erase("shbake");
  t::write_bytes(bare, j.dump());
  const t::RunResult r = t::run_shbake({"verify", map, bare, "--normals", "1000"});
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("carries no shbake record: read as the unity target in the frame z,y,x (its preset") !=
        std::string::npos);
  const nlohmann::json got = verify_json({map, bare});
  CHECK(got["file"]["provenance"] == false);
  check_same_figures(got, native);
  // A filament file written in another frame: its sh.txt cannot say so, --target-axes does.
  REQUIRE(t::run_shbake({"irradiance", map, "-o", sh, "--target", "filament", "--target-axes", "-z,y,x"}).exit_code == 0);
  check_same_figures(verify_json({map, sh, "--target-axes", "-z,y,x"}), native);
  CHECK(worst(verify_json({map, sh})) > 2 * worst(native));  // read in the preset frame: wrong
}

TEST_CASE("verify reads park.hdr's target files with its sun as the native file does", "[cli][verify][targets][hdri]") {
  const auto park_map = t::real_map("polyhaven-1k-hdr/park.hdr");
  if (!park_map) return;
  t::TempDir dir;
  const std::string map = park_map->string();
  const std::vector<std::string> fast = {"--reference-level", "7"};
  const std::string native_file = dir.file("native.json");
  REQUIRE(t::run_shbake({"irradiance", map, "-o", native_file, "--extract-sun"}).exit_code == 0);
  std::vector<std::string> args = {map, native_file};
  args.insert(args.end(), fast.begin(), fast.end());
  const nlohmann::json native = verify_json(args);
  REQUIRE(native["file"]["lights"] == 1);
  for (const std::string& target : engine_targets()) {
    INFO("--target " << target);
    const std::string file = dir.file("park." + target);
    REQUIRE(t::run_shbake({"irradiance", map, "-o", file, "--target", target, "--extract-sun"}).exit_code == 0);
    std::vector<std::string> v = {map, file, "--max-error", bar_above(worst(native), kSameFigures)};
    v.insert(v.end(), fast.begin(), fast.end());
    check_same_figures(verify_json(v), native);
  }
}

TEST_CASE("verify reads a target made from a rotated coefficient file in its frame", "[cli][verify][targets][rotation]") {
  // project --axes A --rotation Q, then irradiance --target: the engine frame is
  // axes(T) A^T Q A; the file records A^T Q A as its environment rotation. The same bake in
  // every frame verifies to the same figures as the unrotated native file.
  t::TempDir dir;
  const std::string coeffs = dir.file("c.json"), plain = dir.file("plain.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "--axes", "x,z,-y", "--rotation", "zyz-deg:10,20,30", "--lmax", "2",
                         "-o", coeffs})
              .exit_code == 0);
  REQUIRE(t::run_shbake({"irradiance", sample_map(), "-o", plain}).exit_code == 0);
  const nlohmann::json native = verify_json({sample_map(), plain});
  for (const std::string target : {"three", "unreal", "directx"}) {
    INFO(target);
    const std::string file = dir.file("rotated." + target);
    REQUIRE(t::run_shbake({"irradiance", coeffs, "--target", target, "-o", file}).exit_code == 0);
    check_same_figures(verify_json({sample_map(), file}), native);
  }
}

}  // namespace t_cli_verify_cli_test
