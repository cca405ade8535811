// SPDX-License-Identifier: MIT
// `shbake rotate` and `shbake project --rotation` end to end: the real binary.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <filesystem>

#include "bake/rotate_coeffs.h"
#include "cli/exit_codes.h"
#include "core/error.h"
#include "io/coeff_json.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"

namespace t_cli_rotate_cli_test {

namespace t = shbake::test;
using shbake::cli::ExitCode;
using nlohmann::json;

namespace {

std::string sample_map() { return t::source_dir() + "/data/sample/studio.exr"; }

/// Runs shbake and returns the output file's JSON, validated against the schema.
json run_to(const std::vector<std::string>& args, const std::string& out) {
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string text = t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, "sh-coefficients.schema.json");
  return json::parse(text);
}

double max_coeff(const json& j) {
  double m = 0;
  for (const auto& row : j["coefficients"]) {
    for (const auto& v : row) m = std::fmax(m, std::fabs(v.get<double>()));
  }
  return m;
}

double max_diff(const json& a, const json& b) {
  double e = 0;
  REQUIRE(a["coefficients"].size() == b["coefficients"].size());
  for (std::size_t i = 0; i < a["coefficients"].size(); ++i) {
    for (std::size_t c = 0; c < a["coefficients"][i].size(); ++c) {
      e = std::fmax(e, std::fabs(a["coefficients"][i][c].get<double>() - b["coefficients"][i][c].get<double>()));
    }
  }
  return e;
}

}  // namespace

TEST_CASE("rotate by R and then by R^-1 returns the input to 1e-12", "[cli][rotate]") {
  t::TempDir dir;
  const std::string a = dir.file("a.json"), b = dir.file("b.json"), c = dir.file("c.json");
  const json orig = run_to({"project", sample_map(), "-o", a, "--lmax", "12"}, a);
  // Each pair is a rotation and its inverse, in different forms.
  const std::vector<std::pair<std::string, std::string>> pairs{
      {"quat:0.9,0.1,-0.3,0.2", "quat:-0.9,0.1,-0.3,0.2"},
      {"zyz-deg:30,1e-10,-75", "zyz-deg:75,-1e-10,-30"},
      {"axis-angle-rad:1,2,3,0.7", "axis-angle-rad:-1,-2,-3,0.7"},
      {"matrix:0,-1,0,1,0,0,0,0,1", "axis-angle-deg:0,0,1,-90"},
      {"axes:-x,y,z", "axes:-x,y,z"},
  };
  for (const auto& [fwd, inv] : pairs) {
    for (const char* method : {"zxzxz", "ivanic-ruedenberg"}) {
      if (fwd.rfind("axis", 0) == 0 && std::string(method) != "zxzxz") continue;  // runtime
      INFO(fwd << " then " << inv << " by " << method);
      const json there = run_to({"rotate", a, "-o", b, "--rotation", fwd, "--method", method}, b);
      CHECK(max_diff(there, orig) > 1e-3 * max_coeff(orig));  // it did move
      const json back = run_to({"rotate", b, "-o", c, "--rotation", inv, "--method", method}, c);
      CHECK(max_diff(back, orig) <= 1e-12 * max_coeff(orig));
      REQUIRE(back["rotations"].size() == 2);
      CHECK(back["rotations"][0]["rotation"] == fwd);
      CHECK(back["rotations"][1]["rotation"] == inv);
      CHECK(back["rotations"][0]["applied_by"] == "rotate");
      CHECK(back["source"] == orig["source"]);        // provenance is kept
      CHECK(back["projection"] == orig["projection"]);
      CHECK(back["convention"]["frame"]["handedness"] == "right");
    }
  }
  // A mirror makes the frame left-handed.
  const json mirrored = run_to({"rotate", a, "-o", b, "--rotation", "axes:-x,y,z"}, b);
  CHECK(mirrored["convention"]["frame"]["handedness"] == "left");
  CHECK(mirrored["convention"]["frame"]["axes"] == "-x,y,z");
  CHECK_FALSE(mirrored["convention"]["frame"].contains("rotation"));
}

TEST_CASE("rotate with axes equals project with --axes, and project --rotation equals project then rotate",
          "[cli][rotate]") {
  t::TempDir dir;
  const std::string plain = dir.file("plain.json"), axes = dir.file("axes.json"),
                    rot = dir.file("rot.json"), direct = dir.file("direct.json");
  const json p = run_to({"project", sample_map(), "-o", plain, "--lmax", "6"}, plain);
  const json pa = run_to({"project", sample_map(), "-o", axes, "--lmax", "6", "--axes=x,z,-y"}, axes);
  const json ra = run_to({"rotate", plain, "-o", rot, "--rotation", "axes:x,z,-y"}, rot);
  // Equal up to rounding (1e-13 of the largest coefficient), with the same frame record.
  CHECK(max_diff(ra, pa) <= 1e-13 * max_coeff(p));
  CHECK(ra["convention"]["frame"] == pa["convention"]["frame"]);

  const std::string spec = "zyz-deg:40,65,-20";
  const json pr = run_to({"project", sample_map(), "-o", direct, "--lmax", "6", "--axes=x,z,-y", "--rotation", spec,
                          "--method", "per-texel"}, direct);
  const json rr = run_to({"rotate", axes, "-o", rot, "--rotation", spec}, rot);
  CHECK(max_diff(pr, rr) <= 1e-13 * max_coeff(p));
  CHECK(pr["convention"]["frame"] == rr["convention"]["frame"]);
  REQUIRE(pr["rotations"].size() == 1);
  CHECK(pr["rotations"][0]["applied_by"] == "project");
  CHECK(pr["rotations"][0]["method"] == "texel directions");
  CHECK(pr["convention"]["frame"].contains("rotation"));
  // Two --rotation options are applied in order: first A then B is the matrix B A.
  const json two = run_to({"project", sample_map(), "-o", direct, "--lmax", "6",
                           "--rotation", "axis-angle-deg:1,0,0,90", "--rotation", "axis-angle-deg:0,0,1,90"}, direct);
  const json one = run_to({"project", sample_map(), "-o", rot, "--lmax", "6", "--axes=z,x,y"}, rot);
  // Rz(90) Rx(90) maps (x, y, z) to (z, x, y): exactly the signed permutation z,x,y.
  CHECK(two["convention"]["frame"]["axes"] == "z,x,y");
  CHECK_FALSE(two["convention"]["frame"].contains("rotation"));
  CHECK(max_diff(two, one) <= 1e-13 * max_coeff(p));
}

TEST_CASE("rotate handles any lmax and channel count, and band 1 is the permuted matrix",
          "[cli][rotate]") {
  t::TempDir dir;
  shbake::io::CoeffDocument doc;
  doc.channels = {"A", "B", "C", "D", "E"};
  doc.coeffs = shbake::sh::ShCoeffs(20, 5);
  doc.color_space.input = "lin_rec709";  // a hand-made file still needs a valid colour record
  doc.color_space.input_source = "format default";
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    for (int c = 0; c < 5; ++c) doc.coeffs(i, c) = std::sin(1.0 + i * 0.37 + c);
  }
  const std::string in = dir.file("in.json"), out = dir.file("out.json");
  t::write_bytes(in, shbake::io::format_coeff_json(doc));
  const json j = run_to({"rotate", in, "-o", out, "--rotation", "axes:x,z,-y"}, out);
  CHECK(j["lmax"] == 20);
  CHECK(j["channels"].size() == 5);
  // (x, y, z) -> (x, z, -y): the output's y' (m = -1) is the input's z (m = 0), its z'
  // (m = 0) is minus the input's y (m = -1), and x (m = 1) stays.
  for (int c = 0; c < 5; ++c) {
    CHECK(j["coefficients"][0][c].get<double>() == Approx(doc.coeffs(0, c)).margin(1e-15));
    CHECK(j["coefficients"][1][c].get<double>() == Approx(doc.coeffs(2, c)).margin(1e-15));
    CHECK(j["coefficients"][2][c].get<double>() == Approx(-doc.coeffs(1, c)).margin(1e-15));
    CHECK(j["coefficients"][3][c].get<double>() == Approx(doc.coeffs(3, c)).margin(1e-15));
  }
  // Stdout works too.
  const t::RunResult r = t::run_shbake({"rotate", in, "-o", "-", "--rotation", "quat:1,0,0,0"});
  REQUIRE(r.exit_code == 0);
  SHBAKE_CHECK_SCHEMA(r.out, "sh-coefficients.schema.json");
  // IR above its stable degree works but warns.
  const t::RunResult ir = t::run_shbake({"rotate", in, "-o", out, "--rotation", "quat:1,2,3,4", "--method", "ivanic-ruedenberg"});
  CHECK(ir.exit_code == 0);
  CHECK(ir.err.empty());  // lmax 20 is within the stable range
}

TEST_CASE("rotate refuses bad input with documented exit codes and no output", "[cli][rotate][errors]") {
  t::TempDir dir;
  const std::string good = dir.file("good.json"), out = dir.file("out.json");
  {
    const t::RunResult r = t::run_shbake({"project", sample_map(), "-o", good, "--lmax", "2"});
    REQUIRE(r.exit_code == 0);
  }
  t::write_bytes(dir.file("text.json"), "not json");
  t::write_bytes(dir.file("wrong.json"), R"({"format": "something else"})");
  struct Case {
    std::vector<std::string> args;
    ExitCode code;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"rotate", good, "-o", out, "--rotation", "quat:1,2"}, ExitCode::usage, "rotation 'quat:1,2': 4 numbers are needed"},
      {{"rotate", good, "-o", out, "--rotation", "matrix:1,0,0,0,2,0,0,0,1"}, ExitCode::usage, "not orthonormal"},
      {{"rotate", good, "-o", out}, ExitCode::usage, "--rotation"},
      {{"rotate", good, "-o", out, "--rotation", "quat:1,0,0,0", "--method", "fast"}, ExitCode::usage, "--method"},
      {{"rotate", dir.file("missing.json"), "-o", out, "--rotation", "quat:1,0,0,0"}, ExitCode::io, "missing.json"},
      {{"rotate", dir.file("text.json"), "-o", out, "--rotation", "quat:1,0,0,0"}, ExitCode::invalid_input, "text.json: reading SH coefficients: not valid JSON"},
      {{"rotate", dir.file("wrong.json"), "-o", out, "--rotation", "quat:1,0,0,0"}, ExitCode::invalid_input, "wrong.json: reading SH coefficients: field 'format'"},
      {{"project", sample_map(), "-o", out, "--rotation", "zyz-deg:1,2"}, ExitCode::usage, "3 numbers are needed"},
  };
  for (const Case& c : cases) {
    const t::RunResult r = t::run_shbake(c.args);
    INFO(c.args[0] << " " << c.message << "\nstderr: " << r.err);
    CHECK(r.exit_code == static_cast<int>(c.code));
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(r.out.empty());
    CHECK_FALSE(std::filesystem::exists(out));
  }
  for (const auto& e : dir.entries()) CHECK(e.find(".tmp-") == std::string::npos);
}

TEST_CASE("rotate_document rotates beyond the X90 table band by band, and refuses IR beyond its stable range",
          "[bake][rotate]") {
  // Above kMaxRotationLmax the rotation runs band by band (sh::rotate_banded). Independent
  // expectations: a rotation acts on each band alone, so bands 0..512 of the result are the
  // X90-table rotation of the file cut at 512 (the two agree to 3e-15 of the band norm,
  // sh/rotation_banded.h; 1e-13 allows for band 512's rounding), and the inverse rotation
  // brings every band back (3e-14 of the band norm at lmax 2800; 1e-13 here too).
  constexpr double kBandTol = 1e-13;
  const int lmax = shbake::sh::kMaxRotationLmax + 8;
  shbake::io::CoeffDocument doc;
  doc.channels = {"Y"};
  doc.coeffs = shbake::sh::ShCoeffs(lmax, 1);
  for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 0) = std::sin(0.37 * i + 1.0) / (1.0 + 0.01 * i);
  const shbake::sh::ShCoeffs original = doc.coeffs;
  const std::vector<shbake::RotationSpec> r{shbake::parse_rotation("zyz-deg:20,50,-35")};
  const std::vector<shbake::RotationSpec> back{shbake::parse_rotation("zyz-deg:35,-50,-20")};
  shbake::bake::rotate_document(doc, r, {});
  REQUIRE(doc.rotations.size() == 1);
  CHECK(doc.rotations[0].method == "zxzxz");
  shbake::sh::ShCoeffs cut(shbake::sh::kMaxRotationLmax, 1);
  for (int i = 0; i < cut.size(); ++i) cut(i, 0) = original(i, 0);
  const shbake::sh::ShCoeffs table = shbake::sh::rotate(cut, r[0].matrix, {shbake::sh::RotationMethod::zxzxz, false});
  const auto band_norm = [](const shbake::sh::ShCoeffs& c, int l) {
    double n = 0.0;
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) n += c(i, 0) * c(i, 0);
    return std::sqrt(n);
  };
  for (int l = 0; l <= shbake::sh::kMaxRotationLmax; ++l) {
    double d = 0.0;
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) d = std::fmax(d, std::fabs(doc.coeffs(i, 0) - table(i, 0)));
    INFO("band " << l);
    REQUIRE(d <= kBandTol * band_norm(original, l));
  }
  shbake::bake::rotate_document(doc, back, {});
  for (int l = 0; l <= lmax; ++l) {
    double d = 0.0;
    for (int i = l * l; i < (l + 1) * (l + 1); ++i) d = std::fmax(d, std::fabs(doc.coeffs(i, 0) - original(i, 0)));
    INFO("band " << l);
    REQUIRE(d <= kBandTol * band_norm(original, l));
  }
  doc = shbake::io::CoeffDocument{};
  doc.channels = {"Y"};
  // Forced IR: accepted up to kIrStableLmax (tests/unit/sh/rotation_test.cpp measures the
  // range), refused as a limit one degree above, before anything is rotated.
  const shbake::bake::RotateOptions ir{shbake::sh::RotationMethod::ivanic_ruedenberg, "sky.json"};
  doc.coeffs = shbake::sh::ShCoeffs(shbake::sh::kIrStableLmax, 1);
  doc.coeffs(0, 0) = 1.0;
  shbake::bake::rotate_document(doc, r, ir);
  CHECK(doc.rotations.at(0).method == "ivanic-ruedenberg");
  doc.coeffs = shbake::sh::ShCoeffs(shbake::sh::kIrStableLmax + 1, 1);
  doc.coeffs(0, 0) = 1.0;
  const shbake::sh::ShCoeffs before = doc.coeffs;
  try {
    shbake::bake::rotate_document(doc, r, ir);
    FAIL("accepted");
  } catch (const shbake::Error& e) {
    CHECK(e.kind() == shbake::ErrorKind::limit);
    CHECK_THAT(e.what(), Catch::Matchers::Contains("sky.json: rotating: ivanic-ruedenberg is stable only up to lmax 32"));
    CHECK_THAT(e.what(), Catch::Matchers::Contains("lmax 33"));
  }
  CHECK(doc.coeffs(0, 0) == before(0, 0));
  CHECK(doc.rotations.size() == 1);
}

TEST_CASE("rotate --method ivanic-ruedenberg beyond lmax 32 exits 5 naming the limit and zxzxz", "[cli][rotate]") {
  t::TempDir dir;
  const std::string in32 = dir.file("l32.json"), in33 = dir.file("l33.json"), out = dir.file("out.json");
  for (const auto& [path, lmax] : {std::pair{in32, 32}, std::pair{in33, 33}}) {
    shbake::io::CoeffDocument doc;
    doc.channels = {"Y"};
    doc.coeffs = shbake::sh::ShCoeffs(lmax, 1);
    for (int i = 0; i < doc.coeffs.size(); ++i) doc.coeffs(i, 0) = std::sin(1.0 + 0.37 * i);
    doc.color_space.input = "lin_rec709";
    doc.color_space.input_source = "format default";
    t::write_bytes(path, shbake::io::format_coeff_json(doc));
  }
  const std::vector<std::string> ir{"--rotation", "zyz-deg:10,20,30", "--method", "ivanic-ruedenberg"};
  std::vector<std::string> ok{"rotate", in32, "-o", out}, refused{"rotate", in33, "-o", out};
  ok.insert(ok.end(), ir.begin(), ir.end());
  refused.insert(refused.end(), ir.begin(), ir.end());
  const t::RunResult r32 = t::run_shbake(ok);
  INFO(r32.err);
  CHECK(r32.exit_code == 0);
  CHECK(r32.err.empty());
  std::filesystem::remove(out);
  const t::RunResult r33 = t::run_shbake(refused);
  INFO(r33.err);
  CHECK(r33.exit_code == static_cast<int>(ExitCode::limit));
  CHECK(r33.err.find("l33.json: rotating: ivanic-ruedenberg is stable only up to lmax 32") != std::string::npos);
  CHECK(r33.err.find("--method zxzxz") != std::string::npos);
  CHECK(r33.err.find('\n') == r33.err.size() - 1);  // one line
  CHECK_FALSE(std::filesystem::exists(out));
  // auto and zxzxz rotate it.
  CHECK(t::run_shbake({"rotate", in33, "-o", out, "--rotation", "zyz-deg:10,20,30"}).exit_code == 0);
}

TEST_CASE("rotate of coefficients near 1.7e308: finite where the rotation is, exit 3 where it is not",
          "[cli][rotate]") {
  t::TempDir dir;
  const std::string out = dir.file("out.json");
  const auto write = [&](const std::string& name, const std::vector<std::pair<int, double>>& values) {
    shbake::io::CoeffDocument doc;
    doc.channels = {"R", "G", "B"};
    doc.coeffs = shbake::sh::ShCoeffs(2, 3);
    for (const auto& [i, v] : values) doc.coeffs(i, 0) = v;
    doc.coeffs(0, 1) = 1.0;
    doc.color_space.input = "lin_rec709";
    doc.color_space.input_source = "format default";
    const std::string path = dir.file(name);
    t::write_bytes(path, shbake::io::format_coeff_json(doc));
    return path;
  };
  // Band 1 (x, y, z) = 1.5e308 (1, 1, 1), norm 2.6e308, under a rotation M whose rows sum
  // to at most 1.044: every rotated value M v is finite (|M v|_i <= 1.57e308), but
  // dense IR sums row 1 as 0.65 y + 0.65 z - 0.39 x, and the first two overflow.
  const std::vector<std::array<double, 3>> m{{-0.64992331357323052, 0.30302324188626717, -0.69697675811373305},
                                             {-0.39395351622746588, 0.64992331357323052, 0.64992331357323052},
                                             {0.64992331357323063, 0.69697675811373283, -0.30302324188626684}};
  std::string spec = "matrix:";
  for (const auto& row : m) {
    for (double v : row) spec += (spec.size() > 7 ? "," : "") + json(v).dump();
  }
  const double v = 1.5e308;
  const std::string fits = write("fits.json", {{0, 1.7e308}, {1, v}, {2, v}, {3, v}, {4, 1e308}});
  for (const char* method : {"auto", "zxzxz", "ivanic-ruedenberg"}) {
    INFO(method);
    const json j = run_to({"rotate", fits, "-o", out, "--rotation", spec, "--method", method}, out);
    // Band 1 holds (y, z, x): y' = m[1] . v, z' = m[2] . v, x' = m[0] . v. The matrix is
    // orthonormal to 1e-16 and snapped to the nearest orthogonal one; zxzxz goes through
    // extracted angles: 1e-14 relative.
    for (const auto& [index, row] : {std::pair{1, 1}, std::pair{2, 2}, std::pair{3, 0}}) {
      const auto& r = m[static_cast<std::size_t>(row)];
      const double expect = v * (r[0] + r[1] + r[2]);
      CHECK(j["coefficients"][index][0].get<double>() == Approx(expect).epsilon(1e-14));
    }
    CHECK(j["coefficients"][0][0].get<double>() == 1.7e308);
  }
  // (x, y, z) = 1.7e308 (1, 1, 1) turned onto an axis has a component 1.7e308 sqrt(3).
  std::filesystem::remove(out);
  const std::string beyond = write("beyond.json", {{1, 1.7e308}, {2, 1.7e308}, {3, 1.7e308}});
  const t::RunResult r = t::run_shbake({"rotate", beyond, "-o", out, "--rotation", "axis-angle-deg:1,-1,0,54.7356103172453"});
  INFO(r.err);
  CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
  CHECK(r.err.find("beyond.json: rotating: coefficient") != std::string::npos);
  CHECK(r.err.find("exceeds the double range") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
}

}  // namespace t_cli_rotate_cli_test
