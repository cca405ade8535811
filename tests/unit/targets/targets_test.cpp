// SPDX-License-Identifier: MIT
// Engine targets (src/targets, io/target_json) against each engine's own shader formula,
// transcribed here from its documented source (formats/targets.md lists the files):
// the exported file is parsed, the engine's packing and shader code are run on its numbers
// at random normals given in the engine's frame, and the result must equal shbake's native
// irradiance E (or E/pi where the engine expects that) at the same physical direction.
//
// The physical direction of an engine normal is found through the engine's own lat-long
// lookup, also transcribed: the engine maps its normal to image coordinates (u, v) of the
// panorama, and formats/conventions.md maps (u, v) to shbake's direction. So the frame
// presets are checked against the engines' image conventions, not against themselves.
//
// Tolerance: 1e-6 relative (the issue's bar) plus, for engines whose shaders hard-code
// six-digit constants (three.js, Godot), the exact effect of those constants' rounding,
// sum_i |c_i,engine - c_i,exact| |term_i|, computed at each normal. The same code with the
// exact constants must match to 1e-12.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <functional>
#include <random>
#include <regex>
#include <sstream>

#include "core/constants.h"
#include "core/error.h"
#include "io/irradiance_json.h"
#include "io/target_json.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "support/engine_frames.h"
#include "support/schema.h"
#include "support/sphere.h"
#include "targets/frame.h"
#include "targets/targets.h"

namespace t_unit_targets_targets_test {

using shbake::Vec3;
using shbake::sh::ShCoeffs;
using shbake::targets::Target;
using json = nlohmann::json;
using shbake::test::engine_to_base;

namespace {

constexpr double kPi = shbake::kPi;
constexpr double kEngineTolerance = 1e-6;  // the issue's bar, relative
constexpr double kExactTolerance = 1e-12;  // exact constants: rounding of ~10 terms

// A positive radiance: a large L00 keeps E >= 1.3 everywhere, so relative errors are
// meaningful (band 1 and 2 contribute at most ~0.7 and ~0.6).
ShCoeffs test_radiance(int lmax, std::uint64_t seed) {
  ShCoeffs l(lmax, 3);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (double& v : l.data()) v = u(rng);
  l(0, 0) = 3.0;
  l(0, 1) = 2.5;
  l(0, 2) = 3.5;
  return l;
}

struct Rgb3 {
  double v[3];
};

// Native reference at the engine normal: E (or E/pi) of the radiance at the same direction.
Rgb3 native(const ShCoeffs& radiance, Vec3 base_dir, double scale) {
  const auto e = shbake::sh::evaluate(shbake::sh::irradiance_from_radiance(radiance), base_dir);
  return {{scale * e[0], scale * e[1], scale * e[2]}};
}

// The target file of `radiance` (and of `lights`, as --extract-sun records them).
std::string export_text(Target t, const ShCoeffs& radiance, const std::vector<shbake::envmap::LightRecord>& lights = {},
                        bool divide_by_pi = false) {
  shbake::targets::TargetInput in;
  in.radiance = radiance;
  in.lights = lights;
  in.divide_by_pi = divide_by_pi;
  const auto data = shbake::targets::convert(t, in);
  shbake::io::IrradianceDocument doc;
  doc.color_space.input = "lin_rec709";
  doc.color_space.input_source = "format default";
  doc.coeffs = ShCoeffs(2, 3);
  doc.window.weights = {1, 1, 1};
  doc.window.rms_change = {0, 0, 0};
  if (!lights.empty()) doc.sun_extraction = shbake::io::SunExtractionRecord{};
  doc.lights = lights;
  const std::string text = shbake::io::format_target(data, doc, "probe");
  if (t != Target::filament) SHBAKE_CHECK_SCHEMA(text, "irradiance-targets.schema.json");
  return text;
}

std::vector<double> numbers(const json& a) {
  std::vector<double> out;
  for (const auto& v : a) out.push_back(v.get<double>());
  return out;
}

// Runs `engine` (returning the engine's value and its constant-rounding bound per channel)
// at random engine normals and compares with the native value.
void check_engine(Target t, const ShCoeffs& radiance, double native_scale,
                  const std::function<void(Vec3, Rgb3&, Rgb3&)>& engine) {
  for (const Vec3 n : shbake::test::random_dirs(300, 1234)) {
    Rgb3 got{}, bound{};
    engine(n, got, bound);
    const Rgb3 ref = native(radiance, engine_to_base(t, n), native_scale);
    for (int c = 0; c < 3; ++c) {
      const double tol = kEngineTolerance * std::fabs(ref.v[c]) + bound.v[c];
      if (!(std::fabs(got.v[c] - ref.v[c]) <= tol)) {
        FAIL(shbake::targets::target_info(t).name << " channel " << c << " at (" << n.x << ", " << n.y
                                                   << ", " << n.z << "): engine " << got.v[c] << " vs native "
                                                   << ref.v[c]);
      }
    }
  }
}

// The nine monomials every Sloan-style shader multiplies: 1, y, z, x, xy, yz, 3z^2-1, xz, x^2-y^2.
std::array<double, 9> monomials(Vec3 n) {
  return {1, n.y, n.z, n.x, n.x * n.y, n.y * n.z, 3 * n.z * n.z - 1, n.x * n.z, n.x * n.x - n.y * n.y};
}

}  // namespace

TEST_CASE("three: shGetIrradianceAt on LightProbe.sh gives E", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 1);
  const json j = json::parse(export_text(Target::three, radiance));
  const std::vector<double> sh = numbers(j["object"]["sh"]);  // SphericalHarmonics3.fromArray
  REQUIRE(sh.size() == 27);
  // three.js lights_pars_begin.glsl.js shGetIrradianceAt, with its constants as parameters.
  auto shader = [&](Vec3 n, int c, const double k[5], double* terms) {
    const double x = n.x, y = n.y, z = n.z;
    auto s = [&](int i) { return sh[static_cast<std::size_t>(3 * i + c)]; };
    const double t[9] = {s(0) * k[0],
                         s(1) * 2.0 * k[1] * y,
                         s(2) * 2.0 * k[1] * z,
                         s(3) * 2.0 * k[1] * x,
                         s(4) * 2.0 * k[2] * x * y,
                         s(5) * 2.0 * k[2] * y * z,
                         s(6) * (k[3] * z * z - k[4]),
                         s(7) * 2.0 * k[2] * x * z,
                         s(8) * k[2] * (x * x - y * y)};
    double r = 0;
    for (int i = 0; i < 9; ++i) {
      r += t[i];
      if (terms) terms[i] = t[i];
    }
    return r;
  };
  const double engine[5] = {0.886227, 0.511664, 0.429043, 0.743125, 0.247708};
  const double exact[5] = {shbake::sh::kRhC4, shbake::sh::kRhC2, shbake::sh::kRhC1, shbake::sh::kRhC3,
                           shbake::sh::kRhC5};
  const int band_constant[9] = {0, 1, 1, 1, 2, 2, 3, 2, 2};
  check_engine(Target::three, radiance, 1.0, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    for (int c = 0; c < 3; ++c) {
      double terms[9];
      got.v[c] = shader(n, c, engine, terms);
      bound.v[c] = 0;
      for (int i = 0; i < 9; ++i) {
        const int k = band_constant[i];
        bound.v[c] += std::fabs(terms[i]) * std::fabs(engine[k] - exact[k]) / exact[k];
      }
      // term 6 mixes c3 and c5: bound it by both relative errors.
      bound.v[c] += std::fabs(terms[6]) * std::fabs(engine[4] - exact[4]) / exact[4];
    }
  });
  check_engine(Target::three, radiance, 1.0, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    for (int c = 0; c < 3; ++c) {
      got.v[c] = shader(n, c, exact, nullptr);
      bound.v[c] = kExactTolerance * 10;
    }
  });
}

TEST_CASE("unity: GetShaderConstantsFromNormalizedSH + ShadeSH9 give E/pi", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 2);
  const json j = json::parse(export_text(Target::unity, radiance));
  const std::vector<double> flat = numbers(j["SphericalHarmonicsL2"]["coefficients"]);
  REQUIRE(flat.size() == 27);
  auto probe = [&](int rgb, int i) { return flat[static_cast<std::size_t>(rgb * 9 + i)]; };  // sh[rgb, i]
  // SphericalHarmonicsL2::GetShaderConstantsFromNormalizedSH (Unity, copied in its editor's
  // LookDev and the SRP samples).
  double out[7][4];
  for (int ch = 0; ch < 3; ++ch) {
    out[ch][0] = probe(ch, 3);
    out[ch][1] = probe(ch, 1);
    out[ch][2] = probe(ch, 2);
    out[ch][3] = probe(ch, 0) - probe(ch, 6);
    out[ch + 3][0] = probe(ch, 4);
    out[ch + 3][1] = probe(ch, 5);
    out[ch + 3][2] = probe(ch, 6) * 3.0;
    out[ch + 3][3] = probe(ch, 7);
  }
  out[6][0] = probe(0, 8);
  out[6][1] = probe(1, 8);
  out[6][2] = probe(2, 8);
  out[6][3] = 1.0;
  const char* names[7] = {"unity_SHAr", "unity_SHAg", "unity_SHAb", "unity_SHBr", "unity_SHBg", "unity_SHBb", "unity_SHC"};
  for (int i = 0; i < 7; ++i) {
    const auto exported = numbers(j["shader_constants"][names[i]]);
    for (int k = 0; k < 4; ++k) CHECK(exported[static_cast<std::size_t>(k)] == out[i][k]);
  }
  // UnityCG.cginc SHEvalLinearL0L1 + SHEvalLinearL2 (ShadeSH9 in linear colour space).
  check_engine(Target::unity, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    const double normal[4] = {n.x, n.y, n.z, 1.0};
    const double vb[4] = {n.x * n.y, n.y * n.z, n.z * n.z, n.z * n.x};  // normal.xyzz * normal.yzzx
    const double vc = n.x * n.x - n.y * n.y;
    for (int c = 0; c < 3; ++c) {
      double x = 0, x1 = 0;
      for (int k = 0; k < 4; ++k) {
        x += out[c][k] * normal[k];
        x1 += out[c + 3][k] * vb[k];
      }
      got.v[c] = x + x1 + out[6][c] * vc;
      bound.v[c] = 0;
    }
  });
}

TEST_CASE("unreal: SetupSkyIrradianceEnvironmentMapConstants + GetSkySHDiffuse give E/pi", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 3);
  const json j = json::parse(export_text(Target::unreal, radiance));
  std::vector<double> v[3] = {numbers(j["FSHVectorRGB3"]["R"]), numbers(j["FSHVectorRGB3"]["G"]),
                              numbers(j["FSHVectorRGB3"]["B"])};
  // SceneRendering.cpp SetupSkyIrradianceEnvironmentMapConstants (SkyIrradiance.R.V[i] ...).
  const double sqrt_pi = std::sqrt(kPi);
  const double c0 = 1.0 / (2 * sqrt_pi), c1 = std::sqrt(3.0) / (3 * sqrt_pi), c2 = std::sqrt(15.0) / (8 * sqrt_pi),
               c3 = std::sqrt(5.0) / (16 * sqrt_pi), c4 = 0.5 * c2;
  double m[7][4];
  for (int ch = 0; ch < 3; ++ch) {
    const auto& V = v[ch];
    m[ch][0] = -c1 * V[3];
    m[ch][1] = -c1 * V[1];
    m[ch][2] = c1 * V[2];
    m[ch][3] = c0 * V[0] - c3 * V[6];
    m[ch + 3][0] = c2 * V[4];
    m[ch + 3][1] = -c2 * V[5];
    m[ch + 3][2] = 3 * c3 * V[6];
    m[ch + 3][3] = -c2 * V[7];
  }
  m[6][0] = c4 * v[0][8];
  m[6][1] = c4 * v[1][8];
  m[6][2] = c4 * v[2][8];
  m[6][3] = 1;
  for (std::size_t i = 0; i < 7; ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      CHECK(j["SkyIrradianceEnvironmentMap"][i][k].get<double>() == Approx(m[i][k]).epsilon(1e-15).margin(1e-300));
    }
  }
  // ReflectionEnvironmentShared.ush GetSkySHDiffuse (max(0, .) is inactive: E > 0).
  check_engine(Target::unreal, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    const double nv[4] = {n.x, n.y, n.z, 1};
    const double vb[4] = {n.x * n.y, n.y * n.z, n.z * n.z, n.z * n.x};
    const double vc = n.x * n.x - n.y * n.y;
    for (int c = 0; c < 3; ++c) {
      double i0 = 0, i1 = 0;
      for (int k = 0; k < 4; ++k) {
        i0 += m[c][k] * nv[k];
        i1 += m[c + 3][k] * vb[k];
      }
      got.v[c] = std::max(0.0, i0 + i1 + m[6][c] * vc);
      bound.v[c] = 0;
    }
  });
}

TEST_CASE("godot: the lightmap-capture shaders give E/pi from probe sh", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 4);
  const json j = json::parse(export_text(Target::godot, radiance));
  REQUIRE(j["sh"].size() == 9);
  auto sh = [&](int i, int c) { return j["sh"][static_cast<std::size_t>(i)][static_cast<std::size_t>(c)].get<double>(); };
  const double exact_c[5] = {shbake::sh::kRhC1, shbake::sh::kRhC2, shbake::sh::kRhC3, shbake::sh::kRhC4, shbake::sh::kRhC5};
  // Godot 4.0-4.2 scene_forward_clustered.glsl: Ramamoorthi-Hanrahan form with c1..c5.
  auto shader_rh = [&](Vec3 w, int c, const double k[5], double& bound) {
    const double t[10] = {k[0] * sh(8, c) * (w.x * w.x - w.y * w.y),
                          k[2] * sh(6, c) * w.z * w.z,
                          k[3] * sh(0, c),
                          -k[4] * sh(6, c),
                          2.0 * k[0] * sh(4, c) * w.x * w.y,
                          2.0 * k[0] * sh(7, c) * w.x * w.z,
                          2.0 * k[0] * sh(5, c) * w.y * w.z,
                          2.0 * k[1] * sh(3, c) * w.x,
                          2.0 * k[1] * sh(1, c) * w.y,
                          2.0 * k[1] * sh(2, c) * w.z};
    const int which[10] = {0, 2, 3, 4, 0, 0, 0, 1, 1, 1};
    double r = 0;
    bound = 0;
    for (int i = 0; i < 10; ++i) {
      r += t[i];
      bound += std::fabs(t[i]) * std::fabs(k[which[i]] - exact_c[which[i]]) / exact_c[which[i]];
    }
    return r;
  };
  // Godot 4.3+ scene_forward_clustered.glsl: per-coefficient c[5] (sqrt(1/4pi) pi, ...).
  const double exact_new[5] = {std::sqrt(1 / (4 * kPi)) * kPi, std::sqrt(3 / (4 * kPi)) * kPi * 2 / 3,
                               std::sqrt(15 / (4 * kPi)) * kPi / 4, std::sqrt(5 / (16 * kPi)) * kPi / 4,
                               std::sqrt(15 / (16 * kPi)) * kPi / 4};
  auto shader_new = [&](Vec3 w, int c, const double k[5], double& bound) {
    const double t[9] = {k[0] * sh(0, c),           k[1] * sh(1, c) * w.y, k[1] * sh(2, c) * w.z,
                         k[1] * sh(3, c) * w.x,     k[2] * sh(4, c) * w.x * w.y, k[2] * sh(5, c) * w.y * w.z,
                         k[3] * sh(6, c) * (3.0 * w.z * w.z - 1.0), k[2] * sh(7, c) * w.x * w.z,
                         k[4] * sh(8, c) * (w.x * w.x - w.y * w.y)};
    const int which[9] = {0, 1, 1, 1, 2, 2, 3, 2, 4};
    double r = 0;
    bound = 0;
    for (int i = 0; i < 9; ++i) {
      r += t[i];
      bound += std::fabs(t[i]) * std::fabs(k[which[i]] - exact_new[which[i]]) / exact_new[which[i]];
    }
    return r;
  };
  const double godot_rh[5] = {0.429043, 0.511664, 0.743125, 0.886227, 0.247708};
  const double godot_new[5] = {0.886227, 1.023327, 0.858086, 0.247708, 0.429043};
  for (int version = 0; version < 2; ++version) {
    check_engine(Target::godot, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
      for (int c = 0; c < 3; ++c) {
        got.v[c] = version == 0 ? shader_rh(n, c, godot_rh, bound.v[c]) : shader_new(n, c, godot_new, bound.v[c]);
      }
    });
    check_engine(Target::godot, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
      for (int c = 0; c < 3; ++c) {
        double unused = 0;
        got.v[c] = version == 0 ? shader_rh(n, c, exact_c, unused) : shader_new(n, c, exact_new, unused);
        bound.v[c] = kExactTolerance * 10;
      }
    });
  }
}

namespace {

// Babylon.js sphericalPolynomial.ts SH3ylmBasisConstants (preScaleForRendering) and
// harmonicsFunctions.fx computeEnvironmentIrradiance (the pre-scaled harmonics path).
double babylon_shader(const std::vector<std::array<double, 3>>& h, Vec3 n, int c) {
  const double k[9] = {std::sqrt(1 / (4 * kPi)),  -std::sqrt(3 / (4 * kPi)),  std::sqrt(3 / (4 * kPi)),
                       -std::sqrt(3 / (4 * kPi)), std::sqrt(15 / (4 * kPi)),  -std::sqrt(15 / (4 * kPi)),
                       std::sqrt(5 / (16 * kPi)), -std::sqrt(15 / (4 * kPi)), std::sqrt(15 / (16 * kPi))};
  const auto mono = monomials(n);
  double r = 0;
  for (std::size_t i = 0; i < 9; ++i) r += h[i][static_cast<std::size_t>(c)] * k[i] * mono[i];
  return r;
}

std::vector<std::array<double, 3>> rows(const json& a) {
  std::vector<std::array<double, 3>> out;
  for (const auto& r : a) out.push_back({r[0].get<double>(), r[1].get<double>(), r[2].get<double>()});
  return out;
}

}  // namespace

TEST_CASE("babylon: preScaleForRendering + computeEnvironmentIrradiance give E/pi", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 5);
  const json j = json::parse(export_text(Target::babylon, radiance));
  const auto h = rows(j["sphericalHarmonics"]);  // SphericalHarmonics.FromArray
  REQUIRE(h.size() == 9);
  check_engine(Target::babylon, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    for (int c = 0; c < 3; ++c) {
      got.v[c] = babylon_shader(h, n, c);
      bound.v[c] = 0;
    }
  });
}

TEST_CASE("gltf: Babylon's EXT_lights_image_based loader and shader give E/pi", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 6);
  const json j = json::parse(export_text(Target::gltf, radiance));
  const json& light = j["extensions"]["EXT_lights_image_based"]["lights"][0];
  // loaders/src/glTF/2.0/Extensions/EXT_lights_image_based.ts: FromArray, scaleInPlace(
  // intensity), convertIrradianceToLambertianRadiance (1/pi), then the harmonics shader.
  auto h = rows(light["irradianceCoefficients"]);
  const double intensity = light["intensity"].get<double>();
  for (auto& r : h) {
    for (double& v : r) v = v * intensity / kPi;
  }
  check_engine(Target::gltf, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    for (int c = 0; c < 3; ++c) {
      got.v[c] = babylon_shader(h, n, c);
      bound.v[c] = 0;
    }
  });
}

TEST_CASE("filament: Irradiance_SphericalHarmonics on cmgen sh.txt gives E/pi", "[targets]") {
  const ShCoeffs radiance = test_radiance(2, 7);
  const std::string text = export_text(Target::filament, radiance);
  // cmgen's outputSh line format; parse the way sh.txt consumers do.
  const std::regex line(R"(\(([^,]+), ([^,]+), ([^)]+)\); // L(\d)(-?\d), irradiance, pre-scaled base)");
  std::vector<std::array<double, 3>> sh;
  std::istringstream in(text);
  std::string s;
  while (std::getline(in, s)) {
    std::smatch m;
    REQUIRE(std::regex_match(s, m, line));
    const int l = std::stoi(m[4]), mm = std::stoi(m[5]);
    REQUIRE(l * (l + 1) + mm == static_cast<int>(sh.size()));
    sh.push_back({std::stod(m[1]), std::stod(m[2]), std::stod(m[3])});
  }
  REQUIRE(sh.size() == 9);
  // shaders/src/light_indirect.fs Irradiance_SphericalHarmonics (max(., 0) inactive).
  check_engine(Target::filament, radiance, 1.0 / kPi, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
    const auto mono = monomials(n);
    for (int c = 0; c < 3; ++c) {
      double r = 0;
      for (std::size_t i = 0; i < 9; ++i) r += sh[i][static_cast<std::size_t>(c)] * mono[i];
      got.v[c] = std::max(r, 0.0);
      bound.v[c] = 0;
    }
  });
}

TEST_CASE("directx: XMSHEvalDirection dotted with the R, G, B arrays gives E", "[targets]") {
  for (const double scale : {1.0, 1.0 / kPi}) {
    const ShCoeffs radiance = test_radiance(2, 8);
    shbake::targets::TargetInput in;
    in.radiance = radiance;
    in.divide_by_pi = scale != 1.0;
    shbake::io::IrradianceDocument doc;
    doc.color_space.input = "lin_rec709";
    doc.color_space.input_source = "format default";
    doc.window.weights = {1, 1, 1};
    doc.window.rms_change = {0, 0, 0};
    const std::string text = shbake::io::format_target(shbake::targets::convert(Target::directx, in), doc, "p");
    SHBAKE_CHECK_SCHEMA(text, "irradiance-targets.schema.json");
    const json j = json::parse(text);
    CHECK(j["order"] == 3);
    const std::vector<double> e[3] = {numbers(j["R"]), numbers(j["G"]), numbers(j["B"])};
    // SHMath/DirectXSH.cpp sh_eval_basis_2 (the constants as printed, full precision).
    auto basis = [](Vec3 d, double b[9]) {
      const double x = d.x, y = d.y, z = d.z, z2 = z * z;
      b[0] = 0.282094791773878140;
      b[2] = 0.488602511902919920 * z;
      b[6] = 0.946174695757560080 * z2 + -0.315391565252520050;
      const double s1 = y, c1 = x;
      b[1] = -0.488602511902919920 * s1;
      b[3] = -0.488602511902919920 * c1;
      b[5] = -1.092548430592079200 * z * s1;
      b[7] = -1.092548430592079200 * z * c1;
      const double s2 = x * s1 + y * c1, c2 = x * c1 - y * s1;
      b[4] = 0.546274215296039590 * s2;
      b[8] = 0.546274215296039590 * c2;
    };
    check_engine(Target::directx, radiance, scale, [&](Vec3 n, Rgb3& got, Rgb3& bound) {
      double b[9];
      basis(n, b);
      for (int c = 0; c < 3; ++c) {
        double r = 0;  // XMSHDot
        for (std::size_t i = 0; i < 9; ++i) r += e[c][i] * b[i];
        got.v[c] = r;
        bound.v[c] = kExactTolerance * 10;
      }
    });
  }
}

TEST_CASE("change_frame re-expresses a function exactly", "[targets]") {
  // Point identity: g(R d) = f(d) for the coefficients g = change_frame(f, R), every
  // signed permutation of the presets and a general rotation, lmax up to 6. The product
  // quadrature is exact for these degrees; rounding of a few hundred terms: 1e-13.
  constexpr double kTolerance = 1e-13;
  const double a = 0.7, b = -1.1;
  const shbake::Mat3 rot = shbake::Mat3::from_rows({std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}) *
                           shbake::Mat3::from_rows({1, 0, 0}, {0, std::cos(b), -std::sin(b)}, {0, std::sin(b), std::cos(b)});
  std::vector<shbake::Mat3> frames = {rot};
  for (const auto& t : shbake::targets::all_targets()) {
    frames.push_back(shbake::targets::axes_matrix(shbake::Axes::parse(t.preset_axes)));
  }
  for (int lmax : {0, 1, 2, 5, 6}) {
    const ShCoeffs f = test_radiance(lmax, 40 + static_cast<std::uint64_t>(lmax));
    for (const auto& r : frames) {
      const ShCoeffs g = shbake::targets::change_frame(f, r);
      for (const Vec3 d : shbake::test::random_dirs(40, 3)) {
        const auto fv = shbake::sh::evaluate(f, d);
        const auto gv = shbake::sh::evaluate(g, r * d);
        for (int c = 0; c < 3; ++c) CHECK(std::fabs(fv[static_cast<std::size_t>(c)] - gv[static_cast<std::size_t>(c)]) <= kTolerance * 10);
      }
    }
  }
}

TEST_CASE("targets refuse what their format cannot hold", "[targets]") {
  shbake::targets::TargetInput in;
  in.radiance = test_radiance(3, 1);
  CHECK_THROWS_AS(shbake::targets::convert(Target::unity, in), shbake::Error);
  in.radiance = test_radiance(2, 1);
  in.divide_by_pi = true;
  CHECK_THROWS_AS(shbake::targets::convert(Target::three, in), shbake::Error);
  in.radiance = test_radiance(0, 1);
  in.divide_by_pi = false;
  CHECK_THROWS_AS(shbake::targets::convert(Target::directx, in), shbake::Error);
  // lmax 1 pads the nine engine coefficients with zeros.
  in.radiance = test_radiance(1, 1);
  const auto d = shbake::targets::convert(Target::filament, in);
  CHECK(d.coeffs.lmax() == 2);
  CHECK(d.coeffs(8, 0) == 0.0);
}

// The light forms of the engines that cannot run here, from their own conventions
// (formats/targets.md, "Lights"), and the scale of every target's light against its SH.
namespace {

constexpr double kDeg = kPi / 180;

std::string export_with_light(Target t, const shbake::envmap::LightRecord& light, bool divide_by_pi = false) {
  return export_text(t, test_radiance(2, 3), {light}, divide_by_pi);
}

// IEC 61966-2-1 decoding, as Godot's srgb_to_linear and Unity's gamma-to-linear conversion.
double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

Vec3 direction_of(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

void check_vec(Vec3 a, Vec3 b) {
  CHECK(a.x == Approx(b.x).margin(1e-12));
  CHECK(a.y == Approx(b.y).margin(1e-12));
  CHECK(a.z == Approx(b.z).margin(1e-12));
}

}  // namespace

TEST_CASE("lights: Unity Unreal Godot and DirectX carry the sun in their own units", "[targets][sun]") {
  shbake::envmap::LightRecord light;
  light.direction = shbake::normalize(Vec3{0.3, 0.5, -0.8});  // base frame
  light.angular_radius = 0.01;
  light.solid_angle = 2 * kPi * (1 - std::cos(0.01));
  light.irradiance = {8.0, 6.0, 2.0};
  const double e_max = 8.0;

  SECTION("unity: colour x intensity = E_sun/pi (URP diffuse has no 1/pi); eulerAngles give forward = -d") {
    const json j = json::parse(export_with_light(Target::unity, light));
    const json& l = j["lights"][0];
    const Vec3 d = shbake::targets::axes_matrix(shbake::Axes::parse("z,y,x")) * light.direction;
    for (int c = 0; c < 3; ++c) {
      CHECK(l["color_linear"][c].get<double>() * l["intensity"].get<double>() == Approx(light.irradiance[c] / kPi));
      CHECK(srgb_decode(l["color"][c].get<double>()) == Approx(l["color_linear"][c].get<double>()).epsilon(1e-12));
    }
    // Unity: rotation = Ry(y) Rx(x) Rz(z), left-handed; forward = R (0, 0, 1).
    const double x = l["eulerAngles"][0].get<double>() * kDeg, y = l["eulerAngles"][1].get<double>() * kDeg;
    check_vec({std::sin(y) * std::cos(x), -std::sin(x), std::cos(y) * std::cos(x)}, -1.0 * d);
    check_vec(direction_of(l["forward"]), -1.0 * d);
  }
  SECTION("unreal: Intensity (lux) x LightColor = E_sun (Diffuse_Lambert has 1/pi); FRotator gives forward = -d") {
    const json j = json::parse(export_with_light(Target::unreal, light));
    const json& l = j["lights"][0];
    const Vec3 d = shbake::targets::axes_matrix(shbake::Axes::parse("-x,-z,y")) * light.direction;
    for (int c = 0; c < 3; ++c) {
      CHECK(l["LightColor"][c].get<double>() * l["Intensity"].get<double>() == Approx(light.irradiance[c]));
    }
    // FRotator::Vector(): (cos P cos Y, cos P sin Y, sin P).
    const double p = l["Rotation"]["Pitch"].get<double>() * kDeg, yaw = l["Rotation"]["Yaw"].get<double>() * kDeg;
    check_vec({std::cos(p) * std::cos(yaw), std::cos(p) * std::sin(yaw), std::sin(p)}, -1.0 * d);
    CHECK(l["LightSourceAngle"].get<double>() == Approx(2 * 0.01 / kDeg));
  }
  SECTION("godot: linear(light_color) x light_energy = E_sun/pi; rotation_degrees give basis z = d") {
    const json j = json::parse(export_with_light(Target::godot, light));
    const json& l = j["lights"][0];
    const Vec3 d = light.direction;  // Godot's frame is shbake's
    for (int c = 0; c < 3; ++c) {
      CHECK(srgb_decode(l["light_color"][c].get<double>()) * l["light_energy"].get<double>() ==
            Approx(light.irradiance[c] / kPi).epsilon(1e-12));
    }
    // Basis::from_euler YXZ: R = Ry Rx Rz; the light shines along -R z, so R z = d.
    const double x = l["rotation_degrees"][0].get<double>() * kDeg, y = l["rotation_degrees"][1].get<double>() * kDeg;
    check_vec({std::sin(y) * std::cos(x), -std::sin(x), std::cos(y) * std::cos(x)}, d);
    CHECK(l["light_angular_distance"].get<double>() == Approx(2 * 0.01 / kDeg));
  }
  SECTION("directx: the light in the SH's scale (E, or E/pi with --divide-by-pi)") {
    for (const bool over_pi : {false, true}) {
      const json j = json::parse(export_with_light(Target::directx, light, over_pi));
      const json& l = j["lights"][0];
      const json& e = l[over_pi ? "irradiance_over_pi" : "irradiance"];
      for (int c = 0; c < 3; ++c) CHECK(e[c].get<double>() == Approx(light.irradiance[c] / (over_pi ? kPi : 1.0)));
    }
  }
  SECTION("every engine light has colour max 1 and carries the largest channel in its intensity") {
    const json b = json::parse(export_with_light(Target::babylon, light))["lights"][0];
    CHECK(b["diffuse"][0] == 1.0);
    CHECK(b["intensity"].get<double>() == Approx(e_max));
    const json g = json::parse(export_with_light(Target::gltf, light));
    const json& gl = g["extensions"]["KHR_lights_punctual"]["lights"][0];
    CHECK(gl["color"][0] == 1.0);
    CHECK(gl["intensity"].get<double>() == Approx(e_max));
    const json three = json::parse(export_with_light(Target::three, light))["object"];
    CHECK(three["type"] == "Group");
    CHECK(three["children"][1]["type"] == "DirectionalLight");
    CHECK(three["children"][1]["intensity"].get<double>() == Approx(e_max));
    CHECK(three["children"][2]["uuid"] == three["children"][1]["target"]);
  }
}

TEST_CASE("engine targets refuse values beyond the float32 range the engine stores", "[targets]") {
  // Every engine loads these numbers as 32-bit floats; FLT_MAX = 3.4028235e38. A radiance
  // whose stored numbers exceed it is refused (invalid input) naming the target, the
  // number and the range, as --shader is; just below it the file is written.
  shbake::io::IrradianceDocument doc;
  doc.color_space.input = "lin_rec709";
  doc.color_space.input_source = "format default";
  doc.window.weights = {1, 1, 1};
  doc.window.rms_change = {0, 0, 0};
  const double flt_max = static_cast<double>(std::numeric_limits<float>::max());
  for (const auto& info : shbake::targets::all_targets()) {
    if (info.target == Target::native) continue;
    INFO(info.name);
    shbake::targets::TargetInput in;
    in.radiance = ShCoeffs(2, 3);
    in.radiance(0, 0) = 1.4e39;  // stored as c L00 with c >= 1/pi for every target
    const auto too_big = shbake::targets::convert(info.target, in);
    try {
      shbake::io::format_target(too_big, doc, "p");
      FAIL("accepted");
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::invalid_input);
      CHECK_THAT(e.what(), Catch::Matchers::Contains("writing the " + std::string(info.name) + " target: ") &&
                               Catch::Matchers::Contains("float32 range") && Catch::Matchers::Contains("3.4e38"));
    }
    // The largest stored value just below FLT_MAX: written.
    double largest = 0.0;
    for (double v : too_big.coeffs.data()) largest = std::fmax(largest, std::fabs(v));
    in.radiance(0, 0) = 1.4e39 * (0.99 * flt_max / largest);
    CHECK_NOTHROW(shbake::io::format_target(shbake::targets::convert(info.target, in), doc, "p"));
  }
  // The message names the number: coefficient 0 of channel R for three.js, and for Unity a
  // shader constant that exceeds the range although every coefficient is within it
  // (unity_SHBr.z = 3 s6, with s6 = p_6 L20 at 2.4e38; in shbake's frame, so that L20 stays).
  shbake::targets::TargetInput in;
  in.radiance = ShCoeffs(2, 3);
  in.radiance(0, 0) = 1.4e39;
  try {
    shbake::io::format_target(shbake::targets::convert(Target::three, in), doc, "p");
    FAIL("accepted");
  } catch (const shbake::Error& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("coefficient 0 (l 0, m 0) of channel R is 1.4e+39"));
  }
  in.radiance(0, 0) = 0.0;
  in.radiance(6, 0) = 2.4e38 / shbake::targets::prescale_over_pi()[6];
  const auto unity = shbake::targets::convert(Target::unity, in, shbake::Axes::parse("x,y,z"));
  REQUIRE(std::fabs(unity.coeffs(6, 0)) < flt_max);
  try {
    shbake::io::format_target(unity, doc, "p");
    FAIL("accepted");
  } catch (const shbake::Error& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("unity_SHBr[2] is 7.2e+38"));
  }
}

TEST_CASE("change_frame of coefficients near the double limit stays finite and exact", "[targets]") {
  // Values near 1.7e308 overflowed in the quadrature's point values. A signed permutation
  // moves band 1 (y, z, x) exactly: z,y,-x (three's frame) sends (x, y, z) to (z, y, -x),
  // so y' = y, z' = -x, x' = z; band 0 stays. Rounding of the exact quadrature: 1e-13.
  ShCoeffs c(2, 3);
  c(0, 0) = 1.7e308;
  c(1, 0) = 1.0e308;   // y
  c(2, 0) = -1.5e308;  // z
  c(3, 0) = 1.2e308;   // x
  c(4, 0) = 1.7e308;
  const ShCoeffs g = shbake::targets::change_frame(c, shbake::targets::axes_matrix(shbake::Axes::parse("z,y,-x")));
  for (double v : g.data()) REQUIRE(std::isfinite(v));
  CHECK(g(0, 0) == Approx(1.7e308).epsilon(1e-13));
  CHECK(g(1, 0) == Approx(1.0e308).epsilon(1e-13));
  CHECK(g(2, 0) == Approx(-1.2e308).epsilon(1e-13));
  CHECK(g(3, 0) == Approx(-1.5e308).epsilon(1e-13));
}

}  // namespace t_unit_targets_targets_test
