// SPDX-License-Identifier: MIT
// io/target_read: every engine-target file io::format_target writes reads back to the
// numbers and lights it was written from (with and without shbake's provenance), its
// layout is detected from its structure alone, and files that say something else, or
// something verify cannot compare, are refused with the documented error kind.
//
// Tolerances: coefficients and scalars are written as shortest round-trip decimals, so they
// read back bit for bit. Light directions written as angles (Unity, Unreal, Godot) or a
// quaternion (glTF) pass through atan2 and back: 1e-14. Colours written sRGB-encoded:
// Godot and Unity as doubles (1e-14 after decoding); three.js as a CSS percentage with 12
// decimals, 5e-15 of the encoded value, at most 2.4 times that once decoded: 1e-13.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <regex>

#include "core/constants.h"
#include "core/error.h"
#include "io/irradiance_json.h"
#include "io/target_json.h"
#include "io/target_read.h"
#include "support/sphere.h"
#include "targets/lights.h"
#include "targets/targets.h"

namespace t_unit_io_target_read_test {

using shbake::Error;
using shbake::ErrorKind;
using shbake::Vec3;
using shbake::sh::ShCoeffs;
using shbake::targets::Target;
using json = nlohmann::json;

namespace {

constexpr double kAngleTolerance = 1e-14;
constexpr double kCssColourTolerance = 1e-13;

ShCoeffs radiance(int lmax) {
  ShCoeffs l(lmax, 3);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (double& v : l.data()) v = u(rng);
  l(0, 0) = 3.0;
  l(0, 1) = 2.5;
  l(0, 2) = 3.5;
  return l;
}

std::vector<shbake::io::LightRecord> two_lights() {
  std::vector<shbake::io::LightRecord> out(2);
  out[0].direction = shbake::normalize(Vec3{0.3, 0.5, -0.8});
  out[0].irradiance = {8.0, 6.0, 2.0};
  out[0].angular_radius = 0.01;
  out[1].direction = shbake::normalize(Vec3{-0.6, 0.2, 0.1});
  out[1].irradiance = {0.5, 0.7, 0.9};
  out[1].angular_radius = 0.004;
  return out;
}

struct Written {
  shbake::targets::EngineData data;
  std::string text;
};

Written write(Target t, bool lights, bool divide_by_pi = false) {
  shbake::targets::TargetInput in;
  in.radiance = radiance(t == Target::directx ? 3 : 2);
  in.divide_by_pi = divide_by_pi;
  if (lights) in.lights = two_lights();
  Written w{shbake::targets::convert(t, in), ""};
  shbake::io::IrradianceDocument doc;
  doc.color_space.input = "lin_rec709";
  doc.color_space.input_source = "format default";
  doc.coeffs = ShCoeffs(2, 3);
  doc.window.weights = {1, 1, 1};
  doc.window.rms_change = {0, 0, 0};
  if (lights) doc.sun_extraction = shbake::io::SunExtractionRecord{};
  doc.lights = in.lights;
  w.text = shbake::io::format_target(w.data, doc, "probe");
  return w;
}

std::vector<Target> engine_targets() {
  std::vector<Target> out;
  for (const auto& info : shbake::targets::all_targets()) {
    if (info.target != Target::native) out.push_back(info.target);
  }
  return out;
}

std::string name_of(Target t) { return std::string(shbake::targets::target_info(t).name); }

// The text without shbake's record (as a user who strips it, or writes the layout by hand).
std::string strip_provenance(Target t, const std::string& text) {
  if (t == Target::filament) return text;
  json j = json::parse(text);
  if (t == Target::three) {
    j["object"].erase("userData");
  } else if (t == Target::gltf) {
    j["extensions"]["EXT_lights_image_based"]["lights"][0].erase("extras");
  } else {
    j.erase("shbake");
  }
  return j.dump(2);
}

void check_read(Target t, const Written& w, const shbake::io::TargetFile& f) {
  CHECK(f.target == t);
  REQUIRE(f.numbers.lmax() == w.data.coeffs.lmax());
  for (int i = 0; i < f.numbers.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) CHECK(f.numbers(i, ch) == w.data.coeffs(i, ch));
  }
  REQUIRE(f.lights.size() == w.data.lights.size());
  const double colour_tol = t == Target::three ? kCssColourTolerance : kAngleTolerance;
  for (std::size_t k = 0; k < f.lights.size(); ++k) {
    const auto expected = shbake::targets::engine_light(t, w.data.scale, w.data.lights[k]);
    const auto& got = f.lights[k];
    CHECK(shbake::length(got.to_light - expected.to_light) <= kAngleTolerance);
    for (std::size_t c = 0; c < 3; ++c) {
      // directx writes colour x intensity as one number per channel.
      const double e = expected.color[c] * expected.intensity, g = got.color[c] * got.intensity;
      CHECK(std::fabs(g - e) <= colour_tol * expected.intensity);
    }
    const bool sized = t != Target::three && t != Target::gltf;  // those have no angular size
    CHECK(got.angular_radius == Approx(sized ? expected.angular_radius : 0.0).epsilon(1e-14));
  }
}

void check_refused(const std::string& text, ErrorKind kind, const std::string& message,
                   std::optional<Target> expected = {}) {
  try {
    shbake::io::parse_target_file(text, "probe.json", expected);
    FAIL("accepted: " << text.substr(0, 200));
  } catch (const Error& e) {
    INFO(e.what());
    CHECK(e.kind() == kind);
    CHECK(std::string(e.what()).find("probe.json: reading SH coefficients: ") == 0);
    CHECK(std::string(e.what()).find(message) != std::string::npos);
  }
}

json parsed(Target t) { return json::parse(write(t, true).text); }

}  // namespace

TEST_CASE("target files read back to the numbers and lights they were written from", "[io][targets][verify]") {
  for (const Target t : engine_targets()) {
    for (const bool lights : {false, true}) {
      INFO(name_of(t) << (lights ? " with lights" : ""));
      const Written w = write(t, lights);
      const auto f = shbake::io::parse_target_file(w.text, "probe.json");
      check_read(t, w, f);
      CHECK(shbake::io::detect_target(w.text) == t);
      if (t == Target::filament) {
        CHECK_FALSE(f.provenance);  // sh.txt has no place for it
      } else {
        REQUIRE(f.provenance);
        CHECK(f.provenance->axes == w.data.frame_axes);
        REQUIRE(f.provenance->kind);
        CHECK(*f.provenance->kind == (w.data.scale == 1.0 ? "irradiance" : "irradiance_over_pi"));
        CHECK(f.provenance->color_space.input == "lin_rec709");
      }
      // The same without the record: found by structure, read the same.
      const std::string bare = strip_provenance(t, w.text);
      CHECK(shbake::io::detect_target(bare) == t);
      const auto g = shbake::io::parse_target_file(bare, "probe.json");
      check_read(t, w, g);
      CHECK_FALSE(g.provenance);
    }
  }
}

TEST_CASE("directx files say their scale through the lights or the record", "[io][targets][verify]") {
  for (const bool over_pi : {false, true}) {
    const Written w = write(Target::directx, true, over_pi);
    const auto f = shbake::io::parse_target_file(w.text, "probe.json");
    REQUIRE(f.over_pi);
    CHECK(*f.over_pi == over_pi);
    check_read(Target::directx, w, f);
    // No lights and no record: the file does not say.
    json j = json::parse(w.text);
    j.erase("shbake");
    j.erase("lights");
    CHECK_FALSE(shbake::io::parse_target_file(j.dump(), "probe.json").over_pi);
  }
}

TEST_CASE("detect_target leaves shbake's native files and other text alone", "[io][targets][verify]") {
  shbake::io::IrradianceDocument doc;
  doc.coeffs = radiance(2);
  doc.window.weights = {1, 1, 1};
  doc.window.rms_change = {0, 0, 0};
  CHECK_FALSE(shbake::io::detect_target(shbake::io::format_irradiance_json(doc)));
  CHECK_FALSE(shbake::io::detect_target("{\"format\": \"shbake.sh-coefficients\", \"coefficients\": [[1, 2, 3]]}"));
  CHECK_FALSE(shbake::io::detect_target("{\"x\": 1}"));
  CHECK_FALSE(shbake::io::detect_target("[1, 2]"));
  CHECK_FALSE(shbake::io::detect_target("hello"));
  CHECK_FALSE(shbake::io::detect_target(""));
  check_refused("{\"x\": 1}", ErrorKind::invalid_input, "none of the engine layouts");
}

TEST_CASE("sh.txt is read in cmgen's own spelling, and its other forms are refused", "[io][targets][verify]") {
  // cmgen's outputSh: fixed 15 decimals, padded fields.
  std::string cmgen;
  int i = 0;
  for (int l = 0; l <= 2; ++l) {
    for (int m = -l; m <= l; ++m, ++i) {
      char line[160];
      std::snprintf(line, sizeof line, "(%18.15f, %18.15f, %18.15f); // L%d%d, irradiance, pre-scaled base\r\n",
                    0.1 * i + 0.05, -0.02 * i, 0.003 * i, l, m);
      cmgen += line;
    }
  }
  const auto f = shbake::io::parse_target_file(cmgen, "probe.json");
  CHECK(f.target == Target::filament);
  CHECK(f.numbers(4, 0) == Approx(0.45).epsilon(1e-15));
  CHECK(f.numbers(8, 1) == Approx(-0.16).epsilon(1e-15));
  CHECK(f.lights.empty());
  CHECK(shbake::io::detect_target(cmgen) == Target::filament);

  // Unlabelled lines are read as IndirectLight::Builder::irradiance numbers.
  std::string bare;
  for (int k = 0; k < 9; ++k) bare += "(" + std::to_string(k) + ", 1, 2);\n";
  CHECK(shbake::io::parse_target_file(bare, "probe.json").numbers(8, 0) == 8.0);

  const std::string radiance_form = std::regex_replace(cmgen, std::regex(", irradiance, pre-scaled base"), "");
  check_refused(radiance_form, ErrorKind::unsupported, "verify reads the pre-scaled irradiance");
  const std::string swapped = std::regex_replace(cmgen, std::regex("L10,"), "L11,", std::regex_constants::format_first_only);
  check_refused(swapped, ErrorKind::invalid_input, "expected L10");
  check_refused(cmgen.substr(0, cmgen.rfind("(")), ErrorKind::invalid_input, "expected 9");
  check_refused(cmgen + "(1, 0, 0); // sun 0, LightManager::Builder::direction\n", ErrorKind::invalid_input,
                "each sun takes four lines");
  check_refused("(1, x, 2); // L00\n" + cmgen, ErrorKind::invalid_input, "line 1 holds something other");
  check_refused("1, 2, 3\n", ErrorKind::invalid_input, "line 1 is not \"(numbers); // label\"");
  check_refused(cmgen, ErrorKind::invalid_input, "laid out as the filament target, not --target unity", Target::unity);
}

TEST_CASE("target files that contradict themselves or hold what verify cannot compare are refused",
          "[io][targets][verify]") {
  SECTION("the record names another target than the layout") {
    json j = parsed(Target::babylon);
    j["shbake"]["target"] = "unity";
    check_refused(j.dump(), ErrorKind::invalid_input, "shbake.target says \"unity\" but the file is laid out as the babylon target");
  }
  SECTION("--target names another layout") {
    check_refused(write(Target::godot, false).text, ErrorKind::invalid_input, "laid out as the godot target, not --target three",
                  Target::three);
  }
  SECTION("a redundant field edited alone") {
    json u = parsed(Target::unity);
    u["shader_constants"]["unity_SHAr"][3] = u["shader_constants"]["unity_SHAr"][3].get<double>() * 1.01;
    check_refused(u.dump(), ErrorKind::invalid_input, "shader_constants disagrees");
    json r = parsed(Target::unreal);
    r["lights"][0]["Rotation"]["Yaw"] = r["lights"][0]["Rotation"]["Yaw"].get<double>() + 1.0;
    check_refused(r.dump(), ErrorKind::invalid_input, "lights[0].forward disagrees");
    json g = parsed(Target::godot);
    g["lights"][0]["basis_z"][0] = 0.0;
    check_refused(g.dump(), ErrorKind::invalid_input, "lights[0].basis_z disagrees");
  }
  SECTION("lights of other types, a rotated image-based light") {
    json three = parsed(Target::three);
    three["object"]["children"][1]["type"] = "PointLight";
    check_refused(three.dump(), ErrorKind::unsupported, "is a PointLight");
    json gltf = parsed(Target::gltf);
    gltf["extensions"]["KHR_lights_punctual"]["lights"][0]["type"] = "spot";
    check_refused(gltf.dump(), ErrorKind::unsupported, "is a \"spot\" light");
    json rotated = parsed(Target::gltf);
    rotated["extensions"]["EXT_lights_image_based"]["lights"][0]["rotation"] = {0.0, 0.7071067811865476, 0.0,
                                                                                0.7071067811865476};
    check_refused(rotated.dump(), ErrorKind::unsupported, "rotation is not the identity");
    json babylon = parsed(Target::babylon);
    babylon["lights"][0]["type"] = 0;
    check_refused(babylon.dump(), ErrorKind::unsupported, "has type 0");
  }
  SECTION("wrong shapes name the field") {
    json d = parsed(Target::directx);
    d["G"].erase(0);
    check_refused(d.dump(), ErrorKind::invalid_input, "G must hold 16 numbers");
    json b = parsed(Target::babylon);
    b["sphericalHarmonics"][4] = "x";
    check_refused(b.dump(), ErrorKind::invalid_input, "sphericalHarmonics[4] must hold 3 numbers");
    json t = parsed(Target::three);
    t["object"]["children"][0].erase("sh");
    check_refused(t.dump(), ErrorKind::invalid_input, "missing field 'LightProbe.sh'");
  }
}

TEST_CASE("three.js scenes and glTF node trees are read as the engines place their lights", "[io][targets][verify]") {
  SECTION("three: a hex colour, a moved group, a light without target") {
    json j = parsed(Target::three);
    json& light = j["object"]["children"][1];
    light["color"] = 0xFF8000;
    // Moving the whole group moves light and target together: the direction is unchanged.
    j["object"]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, -3, 2, 1};
    const auto f = shbake::io::parse_target_file(j.dump(), "probe.json");
    const Vec3 pos{light["matrix"][12].get<double>(), light["matrix"][13].get<double>(), light["matrix"][14].get<double>()};
    CHECK(shbake::length(f.lights[0].to_light - shbake::normalize(pos)) <= kAngleTolerance);
    CHECK(f.lights[0].color[0] == 1.0);
    CHECK(f.lights[0].color[1] == Approx(shbake::targets::srgb_decode(128.0 / 255.0)).epsilon(1e-15));
    CHECK(f.lights[0].color[2] == 0.0);
    // Without a target, three's DirectionalLight aims at the world origin: the group's offset counts.
    light.erase("target");
    const auto g = shbake::io::parse_target_file(j.dump(), "probe.json");
    CHECK(shbake::length(g.lights[0].to_light - shbake::normalize(pos + Vec3{5, -3, 2})) <= kAngleTolerance);
  }
  SECTION("glTF: a light node under a rotated parent turns with it") {
    json j = parsed(Target::gltf);
    // A parent node turning a quarter about +X holds the first light's node.
    const double s = std::sqrt(0.5);
    j["nodes"].push_back({{"name", "parent"}, {"rotation", {s, 0.0, 0.0, s}}, {"children", {0}}});
    j["scenes"][0]["nodes"] = {2, 1};
    const auto f = shbake::io::parse_target_file(j.dump(), "probe.json");
    const auto plain = shbake::io::parse_target_file(parsed(Target::gltf).dump(), "probe.json");
    const Vec3 d = plain.lights[0].to_light;
    CHECK(shbake::length(f.lights[0].to_light - Vec3{d.x, -d.z, d.y}) <= kAngleTolerance);
    j["nodes"][2]["children"] = {2};
    check_refused(j.dump(), ErrorKind::invalid_input, "nodes form a cycle");
  }
}

}  // namespace t_unit_io_target_read_test
