// SPDX-License-Identifier: MIT
// The files `shbake irradiance --target` writes, loaded and evaluated by the engines' own
// code (tests/engines, support/engines.h): three.js (ObjectLoader, LightProbe,
// SphericalHarmonics3.getIrradianceAt, DirectionalLight), Babylon.js (SphericalHarmonics ->
// SphericalPolynomial, Light.Parse, its PBR shader functions), glTF (the Khronos
// glTF-Validator, and Babylon.js's glTF loader with EXT_lights_image_based and
// KHR_lights_punctual) and Filament (IndirectLight and a SUN light on the NOOP backend).
//
// Every adapter reports, per normal in the engine's frame, the outgoing radiance of a white
// Lambertian surface from the environment and from the lights: E(n) / pi. The normal's
// physical direction comes from the engine's own lat-long lookup (support/engine_frames.h),
// so a wrong frame, sign or scale in a target fails here.
//
// Tolerances (per normal and channel, in irradiance units):
//  * engine arithmetic, proportional to M(n) = the sum of the magnitudes of the terms the
//    engine adds (its numbers times its polynomial terms at n, from the file itself):
//    three.js 2e-6 M (its shader constants are printed with six decimals; the largest
//    relative rounding among them is 1.6e-6, 0.743125 for 0.7431238); Babylon.js and glTF
//    1e-12 M (double arithmetic with exact sqrt constants, a few dozen operations);
//    Filament 24 u M, u = 2^-24 (float32: the file's numbers and the normal rounded once,
//    nine products and sums, times pi, the intensity and 1/pi: about 14 roundings, with
//    margin);
//  * shbake's numbers against its native file: 1e-12 of |E| (exact frame change, shortest
//    round-trip decimals);
//  * lights: Babylon.js clamps N.L below at 1e-7 (saturateEps), adding up to 1e-7 of the
//    light's colour * intensity on the far side; three.js reads the colour through sRGB
//    decoding with ten-digit constants (1e-9 of the light term); Filament float32 (24 u of it).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "core/constants.h"
#include "io/irradiance_json.h"
#include "sh/evaluate.h"
#include "support/engine_frames.h"
#include "support/engines.h"
#include "support/hdri.h"
#include "support/maps.h"
#include "support/run.h"
#include "support/sphere.h"
#include "support/temp_dir.h"

namespace t_cli_engines_cli_test {

namespace t = shbake::test;
using shbake::Vec3;
using shbake::targets::Target;
using json = nlohmann::json;
using Rgb = std::array<double, 3>;

namespace {

constexpr double kPi = shbake::kPi;
constexpr double kFloatUlp = 1.0 / 16777216.0;  // 2^-24
constexpr int kNormals = 256;

struct Engine {
  const char* name;
  Target target;
  const char* adapter;                // tests/engines script, empty for Filament
  std::vector<std::string> packages;  // npm packages it needs
  double sky_rel;                     // arithmetic bound, relative to M(n)
  double light_rel;                   // arithmetic bound, relative to the light term
  double light_floor;                 // Babylon's saturateEps: 1e-7 of colour * intensity
};

const Engine kThree{"three.js", Target::three, "three.mjs", {"three"}, 2e-6, 1e-9, 0.0};
const Engine kBabylon{"Babylon.js", Target::babylon, "babylon.mjs", {"@babylonjs/core"}, 1e-12, 1e-12, 1e-7};
const Engine kGltf{"glTF (Babylon.js glTF loader)", Target::gltf, "babylon_gltf.mjs",
                   {"@babylonjs/core", "@babylonjs/loaders"}, 1e-12, 1e-12, 1e-7};
const Engine kFilament{"Filament", Target::filament, "", {}, 24 * kFloatUlp, 24 * kFloatUlp, 0.0};

// The engine's shading of `file`, or nullopt when the engine is not installed (skipped).
std::optional<t::EngineShading> shade(const Engine& e, const std::string& file, const std::vector<Vec3>& normals,
                                      const std::string& scratch) {
  if (e.target == Target::filament) {
    const auto probe = t::filament_probe();
    if (!probe) return std::nullopt;
    return t::run_filament(*probe, file, normals, scratch);
  }
  if (!t::node_engine_available(e.packages)) return std::nullopt;
  return t::run_node_adapter(e.adapter, file, normals, scratch);
}

// The nine polynomial terms (absolute values; 3z^2 - 1 bounded by 3z^2 + 1, its two parts).
std::array<double, 9> term_sizes(Vec3 n) {
  return {1, std::fabs(n.y), std::fabs(n.z), std::fabs(n.x), std::fabs(n.x * n.y), std::fabs(n.y * n.z),
          3 * n.z * n.z + 1, std::fabs(n.x * n.z), std::fabs(n.x * n.x - n.y * n.y)};
}

// The target file's nine RGB numbers and the weights that turn number * term into
// irradiance: M(n) = sum_i w_i |c_i| term_i(n).
struct FileTerms {
  std::array<Rgb, 9> c{};
  std::array<double, 9> w{};
};

FileTerms file_terms(Target target, const std::string& text) {
  constexpr double k[9] = {0.28209479177387814, 0.48860251190291992, 0.48860251190291992, 0.48860251190291992,
                           1.0925484305920791,  1.0925484305920791,  0.31539156525252001, 1.0925484305920791,
                           0.54627421529603954};
  constexpr double a[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
  FileTerms f;
  if (target == Target::filament) {
    std::istringstream in(text);
    std::string line;
    for (int i = 0; i < 9 && std::getline(in, line); ++i) {
      std::sscanf(line.c_str(), "(%lf, %lf, %lf)", &f.c[i][0], &f.c[i][1], &f.c[i][2]);
      f.w[i] = kPi;
    }
    return f;
  }
  const json j = json::parse(text);
  json rows;
  if (target == Target::three) {
    const json& o = j["object"];
    const json& probe = o["type"] == "Group" ? o["children"][0] : o;
    for (int i = 0; i < 9; ++i) rows.push_back({probe["sh"][3 * i], probe["sh"][3 * i + 1], probe["sh"][3 * i + 2]});
  } else if (target == Target::babylon) {
    rows = j["sphericalHarmonics"];
  } else {
    rows = j["extensions"]["EXT_lights_image_based"]["lights"][0]["irradianceCoefficients"];
  }
  for (int i = 0; i < 9; ++i) {
    for (int ch = 0; ch < 3; ++ch) f.c[i][ch] = rows[i][ch].get<double>();
    f.w[i] = target == Target::three ? a[i] * k[i] : (target == Target::babylon ? kPi * k[i] : k[i]);
  }
  return f;
}

Rgb term_magnitude(const FileTerms& f, Vec3 n) {
  const auto m = term_sizes(n);
  Rgb out{};
  for (int i = 0; i < 9; ++i) {
    for (int ch = 0; ch < 3; ++ch) out[ch] += f.w[i] * std::fabs(f.c[i][ch]) * m[i];
  }
  return out;
}

// shbake's native irradiance at a direction of its own frame.
struct Native {
  shbake::io::IrradianceDocument doc;
  Rgb at(Vec3 base_dir) const {
    const auto e = shbake::sh::evaluate(doc.coeffs, base_dir);
    return {e[0], e[1], e[2]};
  }
};

Native read_native(const std::string& path) {
  return {shbake::io::parse_irradiance_json(t::read_bytes(path), path)};
}

// Runs `shbake irradiance MAP --target T -o FILE --native-output NATIVE [extra]`.
void bake(const std::string& map, Target target, const std::string& file, const std::string& native,
          const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"irradiance", map, "--target", std::string(shbake::targets::target_info(target).name),
                                "-o", file, "--native-output", native};
  args.insert(args.end(), extra.begin(), extra.end());
  const t::RunResult r = t::run_shbake(args);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
}

// A smooth, positive sky with content in every band and every channel, asymmetric in all
// three axes (a sign or axis mistake changes E by a large fraction).
t::Rgb smooth_sky(Vec3 d) {
  const double base = 1.0 + 0.35 * d.x - 0.25 * d.y + 0.3 * d.z + 0.2 * d.x * d.y - 0.15 * d.y * d.z +
                      0.1 * d.x * d.z + 0.12 * (d.x * d.x - d.y * d.y);
  return {base, base * (0.9 + 0.05 * d.y), base * (0.8 - 0.06 * d.x)};
}

std::vector<Vec3> engine_normals(std::uint64_t seed) { return t::random_dirs(kNormals, seed); }

void check_sky(const Engine& e, const std::string& file, const Native& native, const t::EngineShading& s,
               const std::vector<Vec3>& normals) {
  const FileTerms terms = file_terms(e.target, t::read_bytes(file));
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const Rgb ref = native.at(t::engine_to_base(e.target, normals[k]));
    const Rgb m = term_magnitude(terms, normals[k]);
    for (int c = 0; c < 3; ++c) {
      const double got = kPi * s.sky[k][c];
      const double tol = e.sky_rel * m[c] + 1e-12 * std::fabs(ref[c]);
      if (!(std::fabs(got - ref[c]) <= tol)) {
        FAIL(e.name << " channel " << c << " at engine normal (" << normals[k].x << ", " << normals[k].y << ", "
                    << normals[k].z << "): engine " << got << ", shbake " << ref[c] << ", tolerance " << tol);
      }
    }
  }
}

void engine_reproduces_native(const Engine& e) {
  t::TempDir dir;
  const std::string map = dir.file("sky.exr");
  t::write_image(map, 256, 128, t::render_latlong(256, 128, smooth_sky));
  const std::string file = dir.file("target.out"), native = dir.file("native.json");
  bake(map, e.target, file, native);
  const auto normals = engine_normals(19);
  const auto s = shade(e, file, normals, dir.path().string());
  if (!s) return;
  check_sky(e, file, read_native(native), *s, normals);
  for (const auto& l : s->lights) CHECK(l == Rgb{0, 0, 0});
}

}  // namespace

TEST_CASE("engine three.js: ObjectLoader + LightProbe getIrradianceAt give shbake's irradiance", "[engines]") {
  engine_reproduces_native(kThree);
}

TEST_CASE("engine Babylon.js: FromArray + FromHarmonics + PBR harmonics shader give shbake's irradiance",
          "[engines]") {
  engine_reproduces_native(kBabylon);
}

TEST_CASE("engine glTF: Babylon.js's EXT_lights_image_based loader and PBR shader give shbake's irradiance",
          "[engines]") {
  engine_reproduces_native(kGltf);
}

TEST_CASE("engine Filament: IndirectLight (NOOP backend) getColorEstimate gives shbake's irradiance", "[engines]") {
  engine_reproduces_native(kFilament);
}

TEST_CASE("engine glTF: the document passes the Khronos glTF-Validator with and without a sun", "[engines]") {
  if (!t::node_engine_available({"gltf-validator"})) return;
  t::TempDir dir;
  const std::string map = dir.file("sun.exr");
  t::write_image(map, 512, 256, t::render_latlong(512, 256, [](Vec3 d) {
    return d.z > 0.9997 ? t::Rgb{3e3, 2.7e3, 2.4e3} : smooth_sky(d);
  }));
  for (const bool sun : {false, true}) {
    const std::string file = dir.file(sun ? "sun.gltf" : "sky.gltf");
    bake(map, Target::gltf, file, dir.file("native.json"), sun ? std::vector<std::string>{"--extract-sun"}
                                                                : std::vector<std::string>{});
    const json report = t::validate_gltf(file);
    INFO((sun ? "with" : "without") << " a sun: " << report.dump(1));
    CHECK(report["numErrors"] == 0);
    CHECK(report["numWarnings"] == 0);
    const json doc = json::parse(t::read_bytes(file));
    CHECK(doc["extensionsUsed"].size() == (sun ? 2u : 1u));
    if (sun) {
      REQUIRE(doc["extensions"]["KHR_lights_punctual"]["lights"].size() == 1);
      CHECK(doc["extensions"]["KHR_lights_punctual"]["lights"][0]["type"] == "directional");
      CHECK(doc["scenes"][0]["nodes"] == json::array({0}));
    }
    // The validator validated KHR_lights_punctual and reported EXT_lights_image_based (a
    // vendor extension it does not know) as an information, not as a warning.
    bool unknown_ext_info = false;
    for (const auto& m : report["messages"]) {
      if (m["code"] == "UNSUPPORTED_EXTENSION") {
        CHECK(m["message"].get<std::string>().find("EXT_lights_image_based") != std::string::npos);
        unknown_ext_info = true;
      }
    }
    CHECK(unknown_ext_info);
  }
}

namespace {

// A smooth sky with a uniform sun disc of angular radius kSunRadius around kSun.
constexpr double kSunRadius = 1.2 * kPi / 180;
const Vec3 kSun = shbake::normalize(Vec3{0.5, 0.6, 0.62});
constexpr t::Rgb kSunRadiance{5000, 4500, 3750};
bool in_sun(Vec3 d) { return dot(d, kSun) > std::cos(kSunRadius); }

// E_true(n): every texel of a W x H lat-long map, brute force, at shbake-frame directions.
std::vector<Rgb> brute_force(const std::vector<float>& rgb, int w, int h, const std::vector<Vec3>& dirs) {
  const t::LatLongTexels texels(rgb, w, h);
  std::vector<Rgb> out;
  for (const Vec3 d : dirs) {
    const auto e = texels.integrate(d, [](double x) { return std::max(x, 0.0); });
    out.push_back({static_cast<double>(e[0]), static_cast<double>(e[1]), static_cast<double>(e[2])});
  }
  return out;
}

std::vector<Vec3> base_dirs(Target target, const std::vector<Vec3>& normals) {
  std::vector<Vec3> out;
  for (const Vec3 n : normals) out.push_back(t::engine_to_base(target, n));
  return out;
}

// The engine's sky plus its lights against the whole map's brute-force irradiance, within
// the residual SH's own error (shbake's native SH of the map without the sun against the
// brute force of that residual), the directional-light error where the disc straddles the
// horizon (both the texel sum and the light's Lambert term lie in [0, F max |n . d|], F the
// sun's flux per channel), the engine's arithmetic and 1e-9 of E (long double texel sums
// of a float map).
void engine_carries_the_sun(const Engine& e) {
  t::TempDir dir;
  constexpr int w = 512, h = 256;
  const auto sky_only = t::render_latlong(w, h, [](Vec3 d) { return in_sun(d) ? t::Rgb{0, 0, 0} : smooth_sky(d); });
  const auto full = t::render_latlong(w, h, [](Vec3 d) { return in_sun(d) ? kSunRadiance : smooth_sky(d); });
  const std::string map = dir.file("sun.exr");
  t::write_image(map, w, h, full);
  const std::string file = dir.file("target.out"), native_file = dir.file("native.json");
  bake(map, e.target, file, native_file, {"--extract-sun"});
  const Native native = read_native(native_file);
  REQUIRE(native.doc.lights.size() == 1);
  const auto& light = native.doc.lights[0];
  CHECK(dot(light.direction, kSun) > std::cos(0.1 * kSunRadius));

  const auto normals = engine_normals(23);
  const auto s = shade(e, file, normals, dir.path().string());
  if (!s) return;
  const auto dirs = base_dirs(e.target, normals);
  const auto truth = brute_force(full, w, h, dirs);
  const auto residual = brute_force(sky_only, w, h, dirs);
  const FileTerms terms = file_terms(e.target, t::read_bytes(file));
  const double texel = kPi / h * std::sqrt(2.0);
  double worst_pair = 0, worst_sh = 0;
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const Rgb sh = native.at(dirs[k]);
    const Rgb m = term_magnitude(terms, normals[k]);
    const double ns = dot(dirs[k], kSun);
    const bool straddles = std::fabs(ns) < std::sin(kSunRadius + texel);
    for (int c = 0; c < 3; ++c) {
      const double sky = kPi * s->sky[k][c], lit = kPi * s->lights[k][c];
      const double flux = kSunRadiance[c] * 2 * kPi * (1 - std::cos(kSunRadius));
      const double tol = std::fabs(sh[c] - residual[k][c]) + (straddles ? 1.1 * flux * (std::fabs(ns) + std::sin(kSunRadius + texel)) : 0.0) +
                         e.sky_rel * m[c] + e.light_rel * lit + e.light_floor * light.irradiance[c] + 1e-9 * truth[k][c];
      const double err = std::fabs(sky + lit - truth[k][c]);
      worst_pair = std::max(worst_pair, err / truth[k][c]);
      worst_sh = std::max(worst_sh, std::fabs(sky - truth[k][c]) / truth[k][c]);
      if (!(err <= tol)) {
        FAIL(e.name << " channel " << c << " at engine normal (" << normals[k].x << ", " << normals[k].y << ", "
                    << normals[k].z << "): engine sky " << sky << " + light " << lit << " vs brute force "
                    << truth[k][c] << ", tolerance " << tol);
      }
    }
  }
  INFO(e.name << ": largest relative error, sky + light " << worst_pair << ", sky alone " << worst_sh);
  CHECK(worst_sh > 10 * worst_pair);  // the light is there, and it is the missing part
}

// On a real map: the engine's sky plus light (--extract-sun) against the sky alone (no
// extraction), both against the brute-force irradiance of every texel, as RMS over
// kNormals normals and the three channels. The bar: the pair >= 5x closer.
void real_map_pair_beats_sh(const Engine& e, const std::string& name) {
  const auto found = t::real_map("polyhaven-1k-hdr/" + name);
  if (!found) return;
  const std::string map = found->string();
  t::TempDir dir;
  const std::string with = dir.file("with.out"), without = dir.file("without.out");
  bake(map, e.target, with, dir.file("with.json"), {"--extract-sun"});
  bake(map, e.target, without, dir.file("without.json"));
  REQUIRE(!read_native(dir.file("with.json")).doc.lights.empty());
  const auto normals = engine_normals(29);
  const auto pair = shade(e, with, normals, dir.path().string());
  if (!pair) return;
  const auto alone = shade(e, without, normals, dir.path().string());
  int w = 0, h = 0;
  const auto rgb = t::read_image_rgb(map, w, h);
  const auto truth = brute_force(rgb, w, h, base_dirs(e.target, normals));
  double sum_pair = 0, sum_sh = 0, sum_truth = 0;
  for (std::size_t k = 0; k < normals.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      const double p = kPi * (pair->sky[k][c] + pair->lights[k][c]), a = kPi * (alone->sky[k][c] + alone->lights[k][c]);
      sum_pair += (p - truth[k][c]) * (p - truth[k][c]);
      sum_sh += (a - truth[k][c]) * (a - truth[k][c]);
      sum_truth += truth[k][c] * truth[k][c];
    }
  }
  const double rms_pair = std::sqrt(sum_pair / sum_truth), rms_sh = std::sqrt(sum_sh / sum_truth);
  INFO(e.name << " on " << name << ": relative RMS error, SH + light " << rms_pair << ", SH alone " << rms_sh
              << " (" << rms_sh / rms_pair << "x)");
  CHECK(rms_sh >= 5 * rms_pair);
}

// An irradiance representation written for an engine (--representation NAME --target):
// the engine's sky plus lights against the representation's own E(n), from the file
// --native-output writes (its E_lm and lights, evaluated here), within the engine's
// arithmetic (as above) and 1e-12 of E (the frame change and round-trip decimals).
void engine_reproduces_representation(const Engine& e, const std::string& name) {
  t::TempDir dir;
  constexpr int w = 512, h = 256;
  const std::string map = dir.file("sun.exr");
  t::write_image(map, w, h, t::render_latlong(w, h, [](Vec3 d) { return in_sun(d) ? kSunRadiance : smooth_sky(d); }));
  const std::string file = dir.file("target.out"), native = dir.file("representation.json");
  const t::RunResult r = t::run_shbake({"irradiance", map, "--representation", name, "--target",
                                        std::string(shbake::targets::target_info(e.target).name), "-o", file,
                                        "--native-output", native});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json rep = json::parse(t::read_bytes(native));
  shbake::sh::ShCoeffs coeffs(rep["lmax"].get<int>(), 3);
  for (int i = 0; i < coeffs.size(); ++i) {
    for (int c = 0; c < 3; ++c) coeffs(i, c) = rep["coefficients"][static_cast<std::size_t>(i)][c].get<double>();
  }
  const auto own = [&](Vec3 d) {
    const auto sh = shbake::sh::evaluate(coeffs, d);
    Rgb out{sh[0], sh[1], sh[2]};
    for (const auto& l : rep["lights"]) {
      const Vec3 to{l["direction"][0].get<double>(), l["direction"][1].get<double>(), l["direction"][2].get<double>()};
      for (int c = 0; c < 3; ++c) out[c] += l["irradiance"][c].get<double>() * std::max(0.0, dot(d, to));
    }
    return out;
  };
  double brightest_light = 0;
  for (const auto& l : rep["lights"]) {
    for (int c = 0; c < 3; ++c) brightest_light = std::max(brightest_light, l["irradiance"][c].get<double>());
  }
  const auto normals = engine_normals(31);
  const auto s = shade(e, file, normals, dir.path().string());
  if (!s) return;
  const FileTerms terms = file_terms(e.target, t::read_bytes(file));
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const Rgb ref = own(t::engine_to_base(e.target, normals[k]));
    const Rgb m = term_magnitude(terms, normals[k]);
    for (int c = 0; c < 3; ++c) {
      const double sky = kPi * s->sky[k][c], lit = kPi * s->lights[k][c];
      const double tol = e.sky_rel * m[c] + e.light_rel * lit + e.light_floor * brightest_light + 1e-12 * std::fabs(ref[c]);
      if (!(std::fabs(sky + lit - ref[c]) <= tol)) {
        FAIL(e.name << " " << name << " channel " << c << " at engine normal (" << normals[k].x << ", " << normals[k].y
                    << ", " << normals[k].z << "): engine " << sky << " + " << lit << ", representation " << ref[c]
                    << ", tolerance " << tol);
      }
    }
  }
}

}  // namespace

TEST_CASE("engine three.js: SH plus DirectionalLight equal the map's irradiance", "[engines][sun]") {
  engine_carries_the_sun(kThree);
}
TEST_CASE("engine Babylon.js: SH plus Light.Parse DirectionalLight equal the map's irradiance", "[engines][sun]") {
  engine_carries_the_sun(kBabylon);
}
TEST_CASE("engine glTF: EXT_lights_image_based plus KHR_lights_punctual equal the map's irradiance",
          "[engines][sun]") {
  engine_carries_the_sun(kGltf);
}
TEST_CASE("engine Filament: IndirectLight plus SUN light equal the map's irradiance", "[engines][sun]") {
  engine_carries_the_sun(kFilament);
}

TEST_CASE("engine three.js: on park.hdr and sunrise.hdr the sun makes the SH >= 5x closer", "[engines][sun][hdri]") {
  for (const char* m : {"park.hdr", "sunrise.hdr"}) real_map_pair_beats_sh(kThree, m);
}
TEST_CASE("engine Babylon.js: on park.hdr and sunrise.hdr the sun makes the SH >= 5x closer", "[engines][sun][hdri]") {
  for (const char* m : {"park.hdr", "sunrise.hdr"}) real_map_pair_beats_sh(kBabylon, m);
}
TEST_CASE("engine glTF: on park.hdr and sunrise.hdr the sun makes the SH >= 5x closer", "[engines][sun][hdri]") {
  for (const char* m : {"park.hdr", "sunrise.hdr"}) real_map_pair_beats_sh(kGltf, m);
}
TEST_CASE("engine Filament: on park.hdr and sunrise.hdr the sun makes the SH >= 5x closer", "[engines][sun][hdri]") {
  for (const char* m : {"park.hdr", "sunrise.hdr"}) real_map_pair_beats_sh(kFilament, m);
}

TEST_CASE("engines: the lN representations (l1, l2+nonneg, l1+sun, l2+sun+hann) give the representation's irradiance",
          "[engines][representation]") {
  for (const Engine& e : {kThree, kBabylon, kGltf, kFilament}) {
    for (const char* name : {"l1", "l2+nonneg", "l1+sun", "l2+sun+hann"}) {
      INFO(e.name << " " << name);
      engine_reproduces_representation(e, name);
    }
  }
}

}  // namespace t_cli_engines_cli_test
