// SPDX-License-Identifier: MIT
// `shbake irradiance` end to end: the real binary on the bundled sample and on coefficient
// files written by `shbake project`.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli/exit_codes.h"
#include "support/hdri.h"
#include "support/json_checks.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_irradiance_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

nlohmann::json run_json(const std::vector<std::string>& args) {
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "irradiance.schema.json");
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE("irradiance writes schema-valid JSON, identical for --threads 1 and 2", "[cli][irradiance]") {
  t::TempDir dir;
  const std::string one = dir.file("one.json"), two = dir.file("two.json");
  for (const auto& [out, threads] : std::vector<std::pair<std::string, std::string>>{{one, "1"}, {two, "2"}}) {
    const t::RunResult r = t::run_shbake({"irradiance", sample_map(), "-o", out, "--lmax", "4",
                                          "--threads", threads, "--window", "nonnegative"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.empty());
  }
  const std::string text = t::read_bytes(one);
  CHECK(text == t::read_bytes(two));
  SHBAKE_CHECK_SCHEMA(text, "irradiance.schema.json");
  const auto j = nlohmann::json::parse(text);
  CHECK(j["kind"] == "irradiance");
  CHECK(j["coefficients"].size() == 25);
  CHECK(j["matrices"]["R"].size() == 4);
  CHECK(j["source"]["layout"] == "latlong");
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("irradiance of a coefficient file equals irradiance of the map", "[cli][irradiance]") {
  // At the same lmax the coefficient file holds the map's radiance coefficients exactly
  // (shortest round-trip numbers), so both routes give the same bits. A file of lmax 6 was
  // summed over a different number of lanes (a function of lmax), so its first 9
  // coefficients differ from the lmax 2 ones by rounding only: 1e-13 of L00.
  t::TempDir dir;
  const std::string coeffs2 = dir.file("sky2.sh.json"), coeffs6 = dir.file("sky6.sh.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs2, "--lmax", "2"}).exit_code == 0);
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs6, "--lmax", "6"}).exit_code == 0);
  const auto from_map = run_json({"irradiance", sample_map(), "-o", "-", "--divide-by-pi"});
  const auto from_file = run_json({"irradiance", coeffs2, "-o", "-", "--divide-by-pi"});
  CHECK(from_file["kind"] == "irradiance_over_pi");
  CHECK(from_file["coefficients"] == from_map["coefficients"]);
  CHECK(from_file["matrices"] == from_map["matrices"]);
  CHECK(from_file["input"]["kind"] == "radiance");
  CHECK(from_file.find("source") == from_file.end());
  const auto truncated = run_json({"irradiance", coeffs6, "-o", "-", "--divide-by-pi"});
  const double scale = from_map["coefficients"][0][0].get<double>();
  for (std::size_t i = 0; i < 9; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      CHECK(std::fabs(truncated["coefficients"][i][c].get<double>() - from_map["coefficients"][i][c].get<double>()) <=
            1e-13 * scale);
    }
  }
  // E / pi: the constant term of a map's irradiance over pi is L00 (A_0 = pi).
  const auto radiance = nlohmann::json::parse(t::read_bytes(coeffs2));
  CHECK(from_file["coefficients"][0][0].get<double>() ==
        Approx(radiance["coefficients"][0][0].get<double>()).epsilon(1e-15));
}

TEST_CASE("irradiance of a rotated coefficient file keeps the rotation record", "[cli][irradiance][rotation]") {
  // A_l scales whole bands, so it commutes with rotation: the irradiance of rotated
  // radiance is A_l times the rotated radiance (A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4,
  // closed forms). Both sides are one multiplication of the same doubles: 4 ulp.
  constexpr double kProductTolerance = 1e-15;
  t::TempDir dir;
  const std::string coeffs = dir.file("sky.sh.json"), turned = dir.file("turned.sh.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs, "--lmax", "2"}).exit_code == 0);
  const t::RunResult r =
      t::run_shbake({"rotate", coeffs, "-o", turned, "--rotation", "axis-angle-deg:0,1,0,30"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto irr = run_json({"irradiance", turned, "-o", "-"});
  const auto rad = nlohmann::json::parse(t::read_bytes(turned));
  CHECK(irr["convention"]["frame"] == rad["convention"]["frame"]);
  REQUIRE(irr["rotations"].size() == 1);
  CHECK(irr["rotations"] == rad["rotations"]);
  const double a[3] = {M_PI, 2 * M_PI / 3, M_PI / 4};
  for (int l = 0; l <= 2; ++l) {
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) {
      for (std::size_t c = 0; c < 3; ++c) {
        const double expected = a[l] * rad["coefficients"][static_cast<std::size_t>(i)][c].get<double>();
        CHECK(irr["coefficients"][static_cast<std::size_t>(i)][c].get<double>() ==
              Approx(expected).epsilon(kProductTolerance).margin(1e-300));
      }
    }
  }
}

TEST_CASE("irradiance rejects unusable coefficient files and option mixes", "[cli][irradiance]") {
  t::TempDir dir;
  const std::string coeffs = dir.file("sky.sh.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", coeffs, "--lmax", "1"}).exit_code == 0);
  const std::string out = dir.file("out.json");

  t::RunResult r = t::run_shbake({"irradiance", coeffs, "-o", out});  // lmax 2 > 1
  CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
  CHECK(r.err.find("lmax 1") != std::string::npos);

  r = t::run_shbake({"irradiance", coeffs, "-o", out, "--lmax", "1", "--axes=-x,-y,z"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));

  const std::string bad = dir.file("bad.json");
  t::write_bytes(bad, "{\"format\": \"something else\"}");
  r = t::run_shbake({"irradiance", bad, "-o", out});
  CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
  CHECK(r.err.find("bad.json") != std::string::npos);

  r = t::run_shbake({"irradiance", sample_map(), "-o", out, "--window", "triangle"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
  CHECK(dir.entries().size() == 2);  // no output was written
}

TEST_CASE("irradiance --target writes every engine format", "[cli][irradiance][targets]") {
  t::TempDir dir;
  for (const char* target : {"three", "unity", "unreal", "godot", "babylon", "gltf", "directx"}) {
    INFO(target);
    const std::string native = dir.file(std::string(target) + ".native.json");
    const t::RunResult r = t::run_shbake({"irradiance", sample_map(), "-o", "-", "--target", target,
                                          "--native-output", native});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    SHBAKE_CHECK_SCHEMA(r.out, "irradiance-targets.schema.json");
    SHBAKE_CHECK_SCHEMA(t::read_bytes(native), "irradiance.schema.json");
    CHECK(r.out.find("\"target\": \"" + std::string(target) + "\"") != std::string::npos);
  }
  const t::RunResult f = t::run_shbake({"irradiance", sample_map(), "-o", "-", "--target", "filament"});
  REQUIRE(f.exit_code == 0);
  CHECK(std::count(f.out.begin(), f.out.end(), '\n') == 9);
  CHECK(f.out.find("); // L00, irradiance, pre-scaled base\n") != std::string::npos);
  CHECK(f.out.find("); // L22, irradiance, pre-scaled base\n") != std::string::npos);
  // --target-axes replaces the preset frame and is recorded.
  const t::RunResult o = t::run_shbake({"irradiance", sample_map(), "-o", "-", "--target", "three",
                                        "--target-axes=x,y,z"});
  REQUIRE(o.exit_code == 0);
  CHECK(nlohmann::json::parse(o.out)["object"]["userData"]["shbake"]["frame"]["axes"] == "x,y,z");
}

TEST_CASE("irradiance --target refuses option mixes it cannot honour", "[cli][irradiance][targets]") {
  t::TempDir dir;
  const std::string out = dir.file("out.json");
  const std::vector<std::vector<std::string>> cases = {
      {"--target", "unity", "--axes=x,z,-y"},
      {"--target", "three", "--divide-by-pi"},
      {"--target", "filament", "--lmax", "3"},
      {"--target", "native", "--target-axes=x,y,z"},
      {"--target", "directx", "--lmax", "6"},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args = {"irradiance", sample_map(), "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const t::RunResult r = t::run_shbake(args);
    INFO(extra[1] << " " << (extra.size() > 2 ? extra[2] : ""));
    CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
  }
  CHECK(dir.entries().empty());
}

TEST_CASE("irradiance --extract-sun is schema-valid and identical for --threads 1 and 2",
          "[cli][irradiance][sun]") {
  t::TempDir dir;
  // A synthetic sky with a 1e5 sun (2 texels of 4.8e-5 sr at this size).
  const std::string map = dir.file("sun.exr");
  t::write_image(map, 512, 256, t::render_latlong(512, 256, [](shbake::Vec3 d) {
    const double v = d.z > 0.9999 ? 1e5 : (d.y > 0 ? 1.0 : 0.2);
    return t::Rgb{v, v * 0.9, v * 0.8};
  }));
  std::string text[2];
  for (int k = 0; k < 2; ++k) {
    const t::RunResult r = t::run_shbake({"irradiance", map, "-o", "-", "--extract-sun", "--threads",
                                          k == 0 ? "1" : "2", "--sun-threshold", "500"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    text[k] = r.out;
  }
  CHECK(text[0] == text[1]);
  SHBAKE_CHECK_SCHEMA(text[0], "irradiance.schema.json");
  const auto j = nlohmann::json::parse(text[0]);
  REQUIRE(j["lights"].size() == 1);
  CHECK(j["lights"][0]["direction"][2].get<double>() > 0.9999);
  CHECK(j["sun_extraction"]["threshold_ratio"] == 500.0);
  // Engine targets carry the light, in the engine frame (three: base +Z is engine +X).
  const t::RunResult three = t::run_shbake({"irradiance", map, "-o", "-", "--extract-sun", "--target", "three"});
  REQUIRE(three.exit_code == 0);
  const auto tj = nlohmann::json::parse(three.out);
  CHECK(tj["object"]["userData"]["shbake"]["lights"][0]["direction"][0].get<double>() > 0.9999);

  // A coefficient file has no texels to extract from.
  const std::string coeffs = dir.file("sun.sh.json");
  REQUIRE(t::run_shbake({"project", map, "-o", coeffs}).exit_code == 0);
  const t::RunResult r = t::run_shbake({"irradiance", coeffs, "-o", dir.file("x.json"), "--extract-sun"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::usage));
}

TEST_CASE("irradiance above the searchable lmax and of one-channel files", "[cli][irradiance]") {
  t::TempDir dir;
  // A tiny map keeps the degree-130 projection cheap.
  const std::string map = dir.file("tiny.exr");
  t::write_image(map, 16, 8, t::render_latlong(16, 8, [](shbake::Vec3 d) { return t::Rgb{1 + d.y, 1, 1}; }));
  const std::string coeffs = dir.file("tiny.sh.json");
  REQUIRE(t::run_shbake({"project", map, "-o", coeffs, "--lmax", "130"}).exit_code == 0);
  const auto j = run_json({"irradiance", coeffs, "-o", "-", "--lmax", "130"});
  CHECK(j["window"].find("min_before") == j["window"].end());  // not searched above lmax 128
  CHECK(j["coefficients"].size() == 131u * 131u);
  const t::RunResult r = t::run_shbake({"irradiance", coeffs, "-o", dir.file("x.json"), "--lmax", "130",
                                        "--window", "nonnegative"});
  CHECK(r.exit_code == static_cast<int>(ExitCode::unsupported));

  // One channel: fine natively, refused by engine formats (they hold R, G, B).
  auto c = nlohmann::json::parse(t::read_bytes(coeffs));
  nlohmann::json single = c;
  single["channels"] = {"Y"};
  single["coefficients"] = nlohmann::json::array();
  for (std::size_t i = 0; i < 9; ++i) single["coefficients"].push_back({c["coefficients"][i][0]});
  single["lmax"] = 2;
  single["num_coeffs"] = 9;
  const std::string mono = dir.file("mono.sh.json");
  t::write_bytes(mono, single.dump());
  const auto m = run_json({"irradiance", mono, "-o", "-"});
  CHECK(m["matrices"].contains("Y"));
  CHECK(t::run_shbake({"irradiance", mono, "-o", dir.file("y.json"), "--target", "unity"}).exit_code ==
        static_cast<int>(ExitCode::invalid_input));
}

namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("irradiance says in one line when lmax 2 misleads, and records the figure", "[cli][irradiance][check][hdri]") {
  const auto park_map = t::real_map("polyhaven-1k-hdr/park.hdr");
  if (!park_map) return;
  t::TempDir dir;
  const std::string park = park_map->string();
  const t::RunResult plain = t::run_shbake({"irradiance", park, "-o", "-"});
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(plain.out, "irradiance.schema.json");
  const auto j = nlohmann::json::parse(plain.out);
  const auto& e = j["error_estimate"];
  CHECK(e["misleads"] == true);
  CHECK(e["threshold"] == 0.08);
  // One warning line, with the measured figure as printed (%.3g of 100 x mean_relative) and
  // the remedies.
  CHECK(count_of(plain.err, "misleads") == 1);
  char figure[32];
  std::snprintf(figure, sizeof figure, "off by %.3g %% on average", 100.0 * e["mean_relative"].get<double>());
  const std::size_t at = plain.err.find("misleads");
  const std::size_t begin = plain.err.rfind('\n', at) + 1, end = plain.err.find('\n', at);
  const std::string line = plain.err.substr(begin, end - begin);
  CHECK(line.find("shbake irradiance: warning: ") == 0);
  CHECK(line.find(figure) != std::string::npos);
  CHECK(line.find("and goes negative") != std::string::npos);
  CHECK(line.find("try --extract-sun, --window nonnegative, a higher --lmax (figures in error_estimate)") !=
        std::string::npos);

  // With the sun as a light the warning goes away and the figure drops.
  const t::RunResult sun = t::run_shbake({"irradiance", park, "-o", "-", "--extract-sun"});
  REQUIRE(sun.exit_code == 0);
  CHECK(sun.err.find("misleads") == std::string::npos);
  const auto sun_json = nlohmann::json::parse(sun.out);
  const auto& s = sun_json["error_estimate"];
  CHECK(s["misleads"] == false);
  CHECK(s["mean_relative"].get<double>() < e["mean_relative"].get<double>() / 5);

  // Engine targets carry the same record in their provenance.
  const std::string unity = dir.file("park.unity.json");
  const t::RunResult u = t::run_shbake({"irradiance", park, "-o", unity, "--target", "unity"});
  REQUIRE(u.exit_code == 0);
  CHECK(count_of(u.err, "misleads") == 1);
  const std::string text = t::read_bytes(unity);
  SHBAKE_CHECK_SCHEMA(text, "irradiance-targets.schema.json");
  CHECK(nlohmann::json::parse(text)["shbake"]["error_estimate"] == e);
}

TEST_CASE("irradiance of a smooth map does not warn, a coefficient file has no estimate", "[cli][irradiance][check]") {
  t::TempDir dir;
  const std::string map = dir.file("smooth.exr"), coeffs = dir.file("smooth.sh.json");
  t::write_image(map, 256, 128, t::render_latlong(256, 128, [](shbake::Vec3 d) {
    return t::Rgb{1.0 + 0.3 * d.y + 0.2 * d.x * d.z, 0.8 + 0.25 * d.z, 0.6 + 0.2 * d.x * d.x};
  }));
  const t::RunResult r = t::run_shbake({"irradiance", map, "-o", "-"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("misleads") == std::string::npos);
  CHECK(nlohmann::json::parse(r.out)["error_estimate"]["misleads"] == false);
  REQUIRE(t::run_shbake({"project", map, "-o", coeffs, "--lmax", "2"}).exit_code == 0);
  CHECK_FALSE(run_json({"irradiance", coeffs, "-o", "-"}).contains("error_estimate"));
}

TEST_CASE("irradiance of coefficients near 1.7e308: finite where the result is, exit 3 naming the stage where not",
          "[cli][irradiance]") {
  t::TempDir dir;
  const std::string base = dir.file("base.json");
  REQUIRE(t::run_shbake({"project", sample_map(), "-o", base, "--lmax", "2"}).exit_code == 0);
  const auto write = [&](const std::string& name, const std::vector<std::pair<int, double>>& red) {
    auto j = nlohmann::json::parse(t::read_bytes(base));
    for (auto& row : j["coefficients"]) row = nlohmann::json::array({0.0, 1.0, 1.0});
    for (const auto& [i, v] : red) j["coefficients"][static_cast<std::size_t>(i)][0] = v;
    const std::string path = dir.file(name);
    t::write_bytes(path, j.dump());
    return path;
  };
  // Band 2 at +-1.7e308: E_2m = (pi / 4) L_2m = 1.3e308 is finite, and so are the window's
  // minimum and RMS change (computed scaled by a power of two), where the sums on the way
  // overflowed (exit 6).
  const std::string band2 = write("band2.json", {{0, 1e307}, {4, 1.7e308}, {5, -1.7e308}, {6, 1.7e308}, {7, -1.7e308},
                                                 {8, 1.7e308}});
  const auto j = run_json({"irradiance", band2, "-o", "-", "--window", "nonnegative"});
  CHECK(t::first_nonfinite(j) == "");
  const auto& w = j["window"]["weights"];
  for (int i = 4; i <= 8; ++i) {
    // A_2 L_2m h_2: one rounding each (1e-15).
    const double expect = 0.25 * 3.14159265358979323846 * (i % 2 ? -1.7e308 : 1.7e308) * w[2].get<double>();
    CHECK(j["coefficients"][i][0].get<double>() == Approx(expect).epsilon(1e-15));
  }
  // L00 = 1.7e308: E00 = pi L00 is beyond the double range.
  const std::string dc = write("dc.json", {{0, 1.7e308}});
  const t::RunResult r = t::run_shbake({"irradiance", dc, "-o", dir.file("e.json")});
  INFO(r.err);
  CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
  CHECK(r.err.find("dc.json: irradiance: E_lm = A_l L_lm of coefficient 0, channel 0 exceeds the double range") !=
        std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("e.json")));
}

}  // namespace t_cli_irradiance_cli_test
