// SPDX-License-Identifier: MIT
// The extremes matrix through the real binary (man/shbake.1, LIMITS AND EXTREMES): lmax 0,
// 1, 2 and each command's documented maximum; maps of 1 x 1, 2 x 1, 3 x 3 cube faces and
// 16384 x 8192 texels; texel values 1e-38 (a subnormal float), 65504 (the largest half),
// 3e38 (near the largest float), a 1e6 sun and all zero. Every output is schema-valid and
// finite, or a documented refusal; where a closed form exists the numbers meet it.
//
// Closed forms used (formats/conventions.md: orthonormal real SH, no Condon-Shortley phase):
//  * a constant map c: L_00 = c * Omega / (2 sqrt(pi)), Omega = the solid angles' sum, 4 pi;
//  * a map of one texel of solid angle Omega and value c in direction d: L_lm = c Omega
//    Y_lm(d), so by the addition theorem sum_m L_lm^2 = (c Omega)^2 (2l + 1) / (4 pi)
//    whatever d is;
//  * 2 x 1 lat-long: the texels stand for +X and -X with 2 pi each, so for a constant c only
//    the even-l, x-even terms remain: L_20 = -c pi sqrt(5 / pi), L_22 = c pi sqrt(15 / pi);
//  * a cube of constant faces: the texel set has the cube's symmetry, which no l = 1 or
//    l = 2 harmonic has, so those coefficients vanish (to rounding);
//  * irradiance E_lm = A_l L_lm with A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4 (support/zonal.h).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>

#include "cli/exit_codes.h"
#include "support/json_checks.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/schema.h"
#include "support/temp_dir.h"
#include "support/zonal.h"

namespace t_cli_extremes_cli_test {

namespace fs = std::filesystem;
namespace t = shbake::test;
using shbake::cli::ExitCode;
using Json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Coefficients are sums of at most 2^27 products accumulated in double over fixed lanes:
// relative rounding far below 1e-12 of the largest term (docs/numerics.md#accumulation).
constexpr double kSumTolerance = 1e-12;
// The test's own closed forms evaluated in double: a few ulps.
constexpr double kClosedFormTolerance = 1e-14;
// A band's sum of squares at lmax 2800: 2l + 1 basis values each with relative rounding of
// ~1e-15 from the recurrence (docs/numerics.md#basis-recurrence), squared and summed.
constexpr double kBandTolerance = 1e-10;

const std::array<double, 3> kColour{1.0, 0.5, 0.25};  // exact in half and float

Json run_json(const std::vector<std::string>& args, const std::string& schema, const std::string& out = "-") {
  const t::RunResult r = t::run_shbake(args);
  INFO("shbake " << args[0] << " " << args[1] << "\nstderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const std::string text = out == "-" ? r.out : t::read_bytes(out);
  SHBAKE_CHECK_SCHEMA(text, schema);
  const Json j = Json::parse(text);
  CHECK(t::first_nonfinite(j) == "");
  return j;
}

double coeff(const Json& j, int l, int m, int c) { return j["coefficients"][l * (l + 1) + m][c].get<double>(); }

double band_energy(const Json& j, int l, int c) {
  double e = 0.0;
  for (int m = -l; m <= l; ++m) e += coeff(j, l, m, c) * coeff(j, l, m, c);
  return e;
}

// |a - b| <= tol * scale, with a message.
void check_near(double a, double b, double tol, double scale, const std::string& what) {
  INFO(what << ": " << a << " vs " << b << " (scale " << scale << ")");
  CHECK(std::fabs(a - b) <= tol * scale);
}

struct TinyMap {
  std::string name;
  std::vector<std::string> args;  // the map and any layout options
  std::function<void(const Json&, int lmax)> check;  // closed-form checks of the radiance
};

// One-texel maps: the band energies of the addition theorem (any direction).
void check_one_texel(const Json& j, int lmax) {
  for (int l = 0; l <= lmax; ++l) {
    for (int c = 0; c < 3; ++c) {
      const double expected = std::pow(kColour[c] * 4 * kPi, 2) * (2 * l + 1) / (4 * kPi);
      check_near(band_energy(j, l, c), expected, kSumTolerance, expected, "band energy l=" + std::to_string(l));
    }
  }
}

void check_two_by_one(const Json& j, int lmax) {
  for (int c = 0; c < 3; ++c) {
    const double l00 = kColour[c] * 4 * kPi / (2 * std::sqrt(kPi));
    check_near(coeff(j, 0, 0, c), l00, kSumTolerance, l00, "L00");
    for (int l = 1; l <= lmax; ++l) {
      for (int m = -l; m <= l; ++m) {
        double expected = 0.0;
        if (l == 2 && m == 0) expected = -kColour[c] * kPi * std::sqrt(5 / kPi);
        if (l == 2 && m == 2) expected = kColour[c] * kPi * std::sqrt(15 / kPi);
        check_near(coeff(j, l, m, c), expected, kSumTolerance, l00, "L" + std::to_string(l) + "," + std::to_string(m));
      }
    }
  }
}

void check_cube(const Json& j, int lmax) {
  for (int c = 0; c < 3; ++c) {
    const double l00 = kColour[c] * 4 * kPi / (2 * std::sqrt(kPi));
    check_near(coeff(j, 0, 0, c), l00, kSumTolerance, l00, "L00");
    for (int i = 1; i < (lmax + 1) * (lmax + 1); ++i) {
      check_near(j["coefficients"][i][c].get<double>(), 0.0, kSumTolerance, l00, "coefficient " + std::to_string(i));
    }
  }
}

std::vector<float> constant(int w, int h, std::array<double, 3> c = kColour) {
  std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(c[i % 3]);
  return v;
}

// Project, irradiance (from the map and from the coefficients) and verify of one map at one
// lmax; returns the radiance.
Json project_and_check(const t::TempDir& dir, const std::vector<std::string>& map_args, int lmax,
                       const std::string& tag) {
  const std::string coeffs = dir.file(tag + ".json");
  std::vector<std::string> args{"project"};
  args.insert(args.end(), map_args.begin(), map_args.end());
  args.insert(args.end(), {"-o", coeffs, "--lmax", std::to_string(lmax)});
  const Json radiance = run_json(args, "sh-coefficients.schema.json", coeffs);
  CHECK(radiance["lmax"] == lmax);
  check_near(radiance["projection"]["solid_angle_sum"].get<double>(), 4 * kPi, kSumTolerance, 4 * kPi,
             "solid angle sum");
  const Json irr = run_json({"irradiance", coeffs, "-o", "-", "--lmax", std::to_string(lmax)}, "irradiance.schema.json");
  for (int l = 0; l <= lmax; ++l) {
    for (int m = -l; m <= l; ++m) {
      for (int c = 0; c < 3; ++c) {
        check_near(coeff(irr, l, m, c), t::clamped_cosine_a(l) * coeff(radiance, l, m, c), kClosedFormTolerance,
                   std::fabs(coeff(radiance, 0, 0, c)) * kPi, "E = A_l L");
      }
    }
  }
  std::vector<std::string> verify{"verify"};
  verify.insert(verify.end(), map_args.begin(), map_args.end());
  verify.insert(verify.end(), {coeffs, "--json", "--normals", "64", "--reference-level", "3"});
  const Json v = run_json(verify, "verify.schema.json");
  for (int c = 0; c < 3; ++c) CHECK(v["projection_difference"][c].get<double>() < 1e-14);
  return radiance;
}

}  // namespace

TEST_CASE("tiny maps (1x1, 2x1, 3x3 cube faces) at lmax 0, 1 and 2 meet their closed forms",
          "[cli][extremes]") {
  t::TempDir dir;
  t::write_image(dir.file("one.exr"), 1, 1, constant(1, 1));
  t::write_image(dir.file("two.exr"), 2, 1, constant(2, 1));
  for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
    t::write_image(dir.file(std::string("face_") + f + ".exr"), 3, 3, constant(3, 3));
  }
  t::write_image(dir.file("strip.exr"), 3, 18, constant(3, 18));
  const std::vector<TinyMap> maps{
      {"1x1 lat-long", {dir.file("one.exr"), "--layout", "latlong"}, check_one_texel},
      {"1x1 angular", {dir.file("one.exr"), "--layout", "angular"}, check_one_texel},
      {"1x1 mirror ball", {dir.file("one.exr"), "--layout", "mirrorball"}, check_one_texel},
      {"2x1 lat-long", {dir.file("two.exr")}, check_two_by_one},
      {"3x3 faces", {dir.file("face_{face}.exr")}, check_cube},
      {"3x18 OpenEXR cube strip", {dir.file("strip.exr")}, check_cube},
  };
  for (const TinyMap& map : maps) {
    INFO(map.name);
    for (const int lmax : {0, 1, 2}) {
      INFO("lmax " << lmax);
      const Json radiance = project_and_check(dir, map.args, lmax, "c" + std::to_string(lmax));
      map.check(radiance, lmax);
    }
    std::vector<std::string> info{"info", "--json"};
    info.insert(info.end(), map.args.begin(), map.args.end());
    const Json i = run_json(info, "info.schema.json");
    for (int c = 0; c < 3; ++c) CHECK(i["radiance"]["weighted_mean"][c].get<double>() == Approx(kColour[c]).epsilon(1e-15));
  }
}

namespace {

// The exact solid angle of a texel in row y of a W x H lat-long map (conventions.md).
double latlong_omega(int y, int width, int height) {
  return 2 * kPi / width * (std::cos(kPi * y / height) - std::cos(kPi * (y + 1) / height));
}

struct ValueMap {
  std::string name;
  std::string file;
  std::array<double, 3> value;  // every texel (the sun map: the sky)
  bool half = false;
};

}  // namespace

TEST_CASE("texel values 1e-38, 65504, 3e38, a 1e6 sun and all zero give finite outputs that meet closed forms",
          "[cli][extremes]") {
  t::TempDir dir;
  constexpr int kW = 64, kH = 32;
  constexpr int kSunX = 40, kSunY = 10;
  constexpr double kSun = 1e6;
  const std::vector<ValueMap> maps{
      {"1e-38, a subnormal float", "tiny.exr", {1e-38, 1e-38, 1e-38}},
      {"65504, the largest half", "halfmax.exr", {65504.0, 65504.0, 65504.0}, true},
      {"3e38, near the largest float", "huge.exr", {3e38, 3e38, 3e38}},
      {"a 1e6 sun in a sky of 1", "sun.exr", {1.0, 1.0, 1.0}},
      {"all zero", "zero.exr", {0.0, 0.0, 0.0}},
  };
  for (const ValueMap& m : maps) {
    std::vector<float> v = constant(kW, kH, m.value);
    if (m.file == "sun.exr") {
      for (std::size_t c = 0; c < 3; ++c) v[3 * (kSunY * kW + kSunX) + c] = static_cast<float>(kSun);
    }
    t::WriteOptions options;
    options.half = m.half;
    t::write_image(dir.file(m.file), kW, kH, v, options);
  }
  const double sun_omega = latlong_omega(kSunY, kW, kH);
  for (const ValueMap& m : maps) {
    INFO(m.name);
    const std::string map = dir.file(m.file);
    // What the file holds (a float or half rounding of the value), summed by the closed form.
    const auto stored = static_cast<double>(static_cast<float>(m.value[0]));
    double flux = stored * 4 * kPi;
    if (m.file == "sun.exr") flux += (kSun - stored) * sun_omega;
    const double l00 = flux / (2 * std::sqrt(kPi));
    for (const int lmax : {0, 1, 2}) {
      const Json radiance = project_and_check(dir, {map}, lmax, m.file + std::to_string(lmax));
      for (int c = 0; c < 3; ++c) check_near(coeff(radiance, 0, 0, c), l00, kSumTolerance, std::fabs(l00), "L00");
      if (m.value[0] == 0.0) {
        for (const auto& row : radiance["coefficients"]) CHECK(row == Json::array({0.0, 0.0, 0.0}));
      }
    }
    const Json info = run_json({"info", "--json", map}, "info.schema.json");
    CHECK(info["statistics"]["channels"][0]["min"].get<double>() == stored);
    CHECK(info["statistics"]["channels"][0]["max"].get<double>() == (m.file == "sun.exr" ? kSun : stored));
  }

  {
    INFO("all zero: verify's errors are 0 (not 0/0), preview's exposure is 0 stops");
    const std::string c = dir.file("zero.exr2.json");  // written above at lmax 2
    const Json v = run_json({"verify", dir.file("zero.exr"), c, "--json", "--normals", "64"}, "verify.schema.json");
    CHECK(v["summary"]["irradiance_max_relative"] == 0.0);
    CHECK(v["summary"]["radiance_rms_relative"] == 0.0);
    const t::RunResult p = t::run_shbake({"preview", dir.file("zero.exr"), c, "-o", dir.file("zero-preview")});
    INFO(p.err);
    REQUIRE(p.exit_code == 0);
    const std::string index = t::read_bytes(dir.file("zero-preview/preview.json"));
    SHBAKE_CHECK_SCHEMA(index, "preview.schema.json");
    CHECK(Json::parse(index)["exposure"]["stops"] == 0.0);
  }
  {
    INFO("the sun, extracted as a light, carries its texel's flux");
    const Json e = run_json({"irradiance", dir.file("sun.exr"), "-o", "-", "--extract-sun"}, "irradiance.schema.json");
    REQUIRE(e["lights"].size() == 1);
    const Json& light = e["lights"][0];
    check_near(light["solid_angle"].get<double>(), sun_omega, kClosedFormTolerance, sun_omega, "sun solid angle");
    check_near(light["irradiance"][0].get<double>(), kSun * sun_omega, kSumTolerance, kSun * sun_omega,
               "sun irradiance");
    // The texel centre's direction (conventions.md, Lat-long).
    const double lat = kPi * (0.5 - (kSunY + 0.5) / kH), lon = 2 * kPi * (0.5 - (kSunX + 0.5) / kW);
    const std::array<double, 3> d{std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat)};
    for (int k = 0; k < 3; ++k) check_near(light["direction"][k].get<double>(), d[k], 1e-12, 1.0, "sun direction");
  }
  {
    INFO("3e38: a GLSL snippet cannot hold the irradiance, refused with exit 3");
    const t::RunResult r = t::run_shbake({"irradiance", dir.file("huge.exr"), "-o", dir.file("e.json"), "--shader", "glsl"});
    CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
    CHECK(r.err.find("huge.exr: writing the shader: the value") != std::string::npos);
    CHECK(r.err.find("exceeds the float range of GLSL and HLSL") != std::string::npos);
    CHECK_FALSE(fs::exists(dir.file("e.json")));
    CHECK_FALSE(fs::exists(dir.file("e.glsl")));
  }
  {
    // L00 = 3e38 2 sqrt(pi) = 1.06e39. A target whose stored L00 is c L00 holds it in float32
    // (the engines' type) only if c L00 <= FLT_MAX = 3.4e38: unity and filament store
    // p_0 L00 = 3e38 (the sky's radiance), godot L00 / pi = 3.38e38; three, unreal,
    // babylon store L00 (times 1 or A_0 / pi), gltf and directx A_0 L00 = 3.3e39: refused,
    // exit 3, naming the target and the float range.
    const std::vector<std::pair<std::string, bool>> targets{{"unity", true},  {"filament", true}, {"godot", true},
                                                            {"three", false}, {"unreal", false},  {"babylon", false},
                                                            {"gltf", false},  {"directx", false}};
    for (const auto& [target, fits] : targets) {
      INFO("3e38 map, --target " << target);
      const std::string out = dir.file("t-" + target);
      const t::RunResult r = t::run_shbake({"irradiance", dir.file("huge.exr"), "-o", out, "--target", target});
      INFO(r.err);
      if (fits) {
        CHECK(r.exit_code == 0);
        continue;
      }
      CHECK(r.exit_code == static_cast<int>(ExitCode::invalid_input));
      CHECK(r.err.find("huge.exr: writing the " + target + " target: coefficient 0 (l 0, m 0) of channel R is") !=
            std::string::npos);
      CHECK(r.err.find("outside the float32 range the engine stores (+-3.4e38)") != std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
  {
    INFO("3e38 red through a gamut matrix leaves the float range: saturated, with a warning");
    t::write_image(dir.file("red.exr"), kW, kH, constant(kW, kH, {3e38, 0.0, 0.0}));
    const t::RunResult r = t::run_shbake({"project", dir.file("red.exr"), "-o", "-", "--input-colorspace", "ACEScg"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("saturated to +-FLT_MAX") != std::string::npos);
    const Json j = Json::parse(r.out);
    CHECK(t::first_nonfinite(j) == "");
    const double flt_max = std::numeric_limits<float>::max();
    check_near(coeff(j, 0, 0, 0), flt_max * 4 * kPi / (2 * std::sqrt(kPi)), kSumTolerance, flt_max, "saturated L00");
  }
}

namespace {

constexpr bool kOptimizedBuild = SHBAKE_TEST_OPTIMIZED != 0;

// The largest map of the matrix: 16384 x 8192 = 2^27 texels, half of the default
// --max-pixels. Half RLE of a constant: 13 MB on disk, written one row at a time.
constexpr int kHugeW = 16384, kHugeH = 8192;

}  // namespace

TEST_CASE("a 16384x8192 map streams through project, irradiance, info and verify", "[cli][extremes][slow]") {
  t::TempDir dir;
  const std::string map = dir.file("huge.exr");
  t::WriteOptions options;
  options.half = true;
  options.compression = "rle";
  t::write_image_rows(map, kHugeW, kHugeH, [](int, std::vector<float>& row) {
    for (std::size_t i = 0; i < row.size(); ++i) row[i] = static_cast<float>(kColour[i % 3]);
  }, options);

  // Expected: L00 = 2 sqrt(pi) c; every l = 1 term and the l = 2 terms odd in x, y or z
  // vanish by the texel set's mirror symmetries; L20 and L22 are the quadrature of
  // (3 z^2 - 1) and (x^2 - y^2) over the rows (the columns' mean of cos^2 and sin^2 of the
  // longitude is exactly 1/2), summed here in long double.
  long double q20 = 0, q22 = 0;
  for (int y = 0; y < kHugeH; ++y) {
    const long double lat = kPi * (0.5L - (y + 0.5L) / kHugeH);
    const long double row_omega = 2 * kPi * (std::cos(kPi * y / static_cast<long double>(kHugeH)) -
                                             std::cos(kPi * (y + 1) / static_cast<long double>(kHugeH)));
    const long double c2 = std::cos(lat) * std::cos(lat), s2 = std::sin(lat) * std::sin(lat);
    q20 += row_omega * (1.5L * c2 - 1);
    q22 += row_omega * (0.5L * c2 - s2);
  }
  const std::string coeffs = dir.file("huge.json");
  const Json radiance = run_json({"project", map, "-o", coeffs}, "sh-coefficients.schema.json", coeffs);
  CHECK(radiance["source"]["width"] == kHugeW);
  CHECK(radiance["source"]["height"] == kHugeH);
  CHECK(radiance["projection"]["texels"] == std::int64_t{kHugeW} * kHugeH);
  for (int c = 0; c < 3; ++c) {
    const double l00 = 2 * std::sqrt(kPi) * kColour[c];
    check_near(coeff(radiance, 0, 0, c), l00, kSumTolerance, l00, "L00");
    for (int i = 1; i < 9; ++i) {
      double expected = 0;
      if (i == 6) expected = static_cast<double>(kColour[c] * 0.25L * std::sqrt(5 / kPi) * q20);
      if (i == 8) expected = static_cast<double>(kColour[c] * 0.25L * std::sqrt(15 / kPi) * q22);
      check_near(radiance["coefficients"][i][c].get<double>(), expected, kSumTolerance, l00,
                 "coefficient " + std::to_string(i));
    }
  }
  const Json irr = run_json({"irradiance", coeffs, "-o", "-"}, "irradiance.schema.json");
  check_near(coeff(irr, 0, 0, 0), kPi * coeff(radiance, 0, 0, 0), kClosedFormTolerance, kPi * 2 * std::sqrt(kPi), "E00");

  if (!kOptimizedBuild) {
    WARN("SKIPPED in a Debug build: info, verify and irradiance of the 16384x8192 map itself (minutes "
         "unoptimised; the ci and release presets run them)");
    return;
  }
  const Json from_map = run_json({"irradiance", map, "-o", "-"}, "irradiance.schema.json");
  CHECK(from_map["coefficients"] == irr["coefficients"]);
  const Json info = run_json({"info", "--json", map}, "info.schema.json");
  CHECK(info["statistics"]["texels"] == std::int64_t{kHugeW} * kHugeH);
  for (int c = 0; c < 3; ++c) CHECK(info["radiance"]["weighted_mean"][c].get<double>() == Approx(kColour[c]).epsilon(1e-12));
  const Json v = run_json({"verify", map, coeffs, "--json", "--normals", "256", "--reference-level", "6"},
                          "verify.schema.json");
  for (int c = 0; c < 3; ++c) CHECK(v["projection_difference"][c].get<double>() < 1e-14);
}

namespace {

// Rows "[R, G, B]" of the "coefficients" array of a (large) JSON text, read with strtod and
// reduced to per-band sums of squares as they are read: a 2800 file is 200 MB of text, too
// big to hold as a JSON tree in the test next to shbake doing the same.
std::vector<std::array<double, 3>> band_energies(const std::string& text, int lmax, double& first) {
  std::vector<std::array<double, 3>> energy(static_cast<std::size_t>(lmax) + 1, {0.0, 0.0, 0.0});
  std::size_t at = text.find("\"coefficients\": [");
  REQUIRE(at != std::string::npos);
  at = text.find('[', at + 17);
  int l = 0, i = 0;
  std::int64_t bad = 0;  // numbers that did not parse or are not finite (one check at the end)
  for (int row = 0; row < (lmax + 1) * (lmax + 1); ++row) {
    REQUIRE(at != std::string::npos);
    const char* p = text.c_str() + at + 1;
    for (std::size_t c = 0; c < 3; ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      bad += end == p || !std::isfinite(v) ? 1 : 0;
      if (row == 0 && c == 0) first = v;
      energy[static_cast<std::size_t>(l)][c] += v * v;
      p = end + (c < 2 ? 1 : 0);  // past ", "
    }
    if (++i == 2 * l + 1) {
      ++l;
      i = 0;
    }
    at = text.find('[', static_cast<std::size_t>(p - text.c_str()));
  }
  CHECK(bad == 0);
  return energy;
}

}  // namespace

TEST_CASE("the largest lmax of project, irradiance and verify: 2800, finite, with exact band energies",
          "[cli][extremes][slow]") {
  if (!kOptimizedBuild) {
    WARN("SKIPPED in a Debug build: lmax 2800 end to end writes 200 MB of JSON per file (over a minute "
         "unoptimised; the ci and release presets run it; tests/unit/envmap/project_extremes_test.cpp "
         "checks the projection at 2800 in every build)");
    return;
  }
  t::TempDir dir;
  t::write_image(dir.file("two.exr"), 2, 1, constant(2, 1));
  const int lmax = 2800;
  const std::string coeffs = dir.file("c.json"), irr = dir.file("e.json");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"project", dir.file("two.exr"), "-o", coeffs, "--lmax", std::to_string(lmax)},
           {"irradiance", dir.file("two.exr"), "-o", irr, "--lmax", std::to_string(lmax)},
       }) {
    const t::RunResult r = t::run_shbake(args);
    INFO(args[0] << ": " << r.err);
    REQUIRE(r.exit_code == 0);
  }
  // Above lmax 2800 both refuse (usage).
  CHECK(t::run_shbake({"project", dir.file("two.exr"), "-o", "-", "--lmax", "2801"}).exit_code ==
        static_cast<int>(ExitCode::usage));
  CHECK(t::run_shbake({"irradiance", dir.file("two.exr"), "-o", "-", "--lmax", "2801"}).exit_code ==
        static_cast<int>(ExitCode::usage));
  double l00 = 0, e00 = 0;
  const auto radiance = band_energies(t::read_bytes(coeffs), lmax, l00);
  const auto irradiance = band_energies(t::read_bytes(irr), lmax, e00);
  check_near(l00, 2 * std::sqrt(kPi) * kColour[0], kSumTolerance, l00, "L00");
  check_near(e00, kPi * l00, kClosedFormTolerance, e00, "E00");
  for (int l = 0; l <= lmax; ++l) {
    for (std::size_t c = 0; c < 3; ++c) {
      // 2 x 1 (module comment): 4 pi c^2 (2l + 1) for even l, 0 for odd l.
      const double expected = l % 2 == 0 ? 4 * kPi * kColour[c] * kColour[c] * (2 * l + 1) : 0.0;
      const double scale = 4 * kPi * kColour[c] * kColour[c] * (2 * l + 1);
      const double got = radiance[static_cast<std::size_t>(l)][c];
      const double a = t::clamped_cosine_a(l);
      const double got_e = irradiance[static_cast<std::size_t>(l)][c];
      if (std::fabs(got - expected) > kBandTolerance * scale ||
          std::fabs(got_e - a * a * got) > kBandTolerance * a * a * scale) {
        INFO("l " << l << ", channel " << c);
        CHECK(got == expected);
        CHECK(got_e == a * a * got);
      }
    }
  }
  // verify of the 2800 file: one normal, the coarsest reference; the report is finite.
  const Json v = run_json({"verify", dir.file("two.exr"), coeffs, "--json", "--normals", "1", "--reference-level", "0"},
                          "verify.schema.json");
  CHECK(v["file"]["lmax"] == lmax);
  for (int c = 0; c < 3; ++c) CHECK(v["projection_difference"][c].get<double>() < 1e-14);
}

}  // namespace t_cli_extremes_cli_test
