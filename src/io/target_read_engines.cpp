// SPDX-License-Identifier: MIT
// The flat layouts of io/target_read.h: Unity, Unreal, Godot, Babylon.js and DirectXMath,
// with the redundant fields (shader constants, forward vectors, linear colours) checked
// against the fields the engine takes.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "io/json_input.h"
#include "io/target_read_fields.h"
#include "targets/lights.h"

namespace shbake::io::target_fields {
namespace {

double max_abs(std::span<const double> v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

void check_float4x7(const Fields& f, const targets::Float4x7& expected, const std::vector<std::vector<double>>& written,
                    const std::string& what) {
  double scale = 0.0;
  for (const auto& r : expected) scale = std::max(scale, max_abs(r));
  for (std::size_t i = 0; i < 7; ++i) {
    for (std::size_t k = 0; k < 4; ++k) agree(f, written[i][k], expected[i][k], scale, what);
  }
}

}  // namespace

void read_unity(const Fields& f, const InputJson& j, TargetFile& out) {
  const InputJson& sh = f.get(j, "SphericalHarmonicsL2", "");
  const auto c = f.numbers(f.get(sh, "coefficients", "SphericalHarmonicsL2"), 27, "SphericalHarmonicsL2.coefficients");
  for (int ch = 0; ch < 3; ++ch) {
    for (int i = 0; i < 9; ++i) out.numbers(i, ch) = c[static_cast<std::size_t>(ch * 9 + i)];
  }
  if (const InputJson* k = f.find(j, "shader_constants")) {
    const char* names[7] = {"unity_SHAr", "unity_SHAg", "unity_SHAb", "unity_SHBr", "unity_SHBg", "unity_SHBb", "unity_SHC"};
    std::vector<std::vector<double>> written;
    for (const char* n : names) written.push_back(f.numbers(f.get(*k, n, "shader_constants"), 4, std::string("shader_constants.") + n));
    check_float4x7(f, targets::unity_shader_constants(out.numbers), written, "shader_constants");
  }
  if (const InputJson* lights = array_or_null(f, j, "lights", "")) {
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const InputJson& l = (*lights)[i];
      const std::string w = "lights[" + std::to_string(i) + "]";
      if (f.get(l, "type", w) != "Directional") unsupported(f.name(), w + " is not a Directional light");
      const std::array<double, 3> e = [&] {
        const auto v = f.numbers(f.get(l, "eulerAngles", w), 3, w + ".eulerAngles");
        return std::array<double, 3>{v[0], v[1], v[2]};
      }();
      const Vec3 to_light = targets::to_light_from_unity_euler(e);
      if (const InputJson* fw = f.find(l, "forward")) agree_vec(f, f.vec(*fw, w + ".forward"), -1.0 * to_light, w + ".forward");
      const auto color = srgb_decoded(f.rgb(f.get(l, "color", w), w + ".color", true));
      if (const InputJson* lin = f.find(l, "color_linear")) {
        const auto v = f.rgb(*lin, w + ".color_linear");
        for (std::size_t k = 0; k < 3; ++k) agree(f, v[k], color[k], 1.0, w + ".color_linear");
      }
      const double radius = 0.5 * f.number_or(l, "angular_diameter", 0.0, w) / kDegrees;
      out.lights.push_back(light_of(to_light, color, f.number(f.get(l, "intensity", w), w + ".intensity"), radius));
    }
  }
}

void read_unreal(const Fields& f, const InputJson& j, TargetFile& out) {
  const InputJson& v = f.get(j, "FSHVectorRGB3", "");
  const char* channels[3] = {"R", "G", "B"};
  for (int ch = 0; ch < 3; ++ch) {
    const auto x = f.numbers(f.get(v, channels[ch], "FSHVectorRGB3"), 9, std::string("FSHVectorRGB3.") + channels[ch]);
    for (int i = 0; i < 9; ++i) out.numbers(i, ch) = x[static_cast<std::size_t>(i)];
  }
  if (const InputJson* k = f.find(j, "SkyIrradianceEnvironmentMap")) {
    if (!k->is_array() || k->size() != 7) bad(f.name(), "SkyIrradianceEnvironmentMap must hold 7 float4");
    std::vector<std::vector<double>> written;
    for (std::size_t i = 0; i < 7; ++i) written.push_back(f.numbers((*k)[i], 4, "SkyIrradianceEnvironmentMap"));
    check_float4x7(f, targets::unreal_sky_irradiance_constants(out.numbers), written, "SkyIrradianceEnvironmentMap");
  }
  if (const InputJson* lights = array_or_null(f, j, "lights", "")) {
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const InputJson& l = (*lights)[i];
      const std::string w = "lights[" + std::to_string(i) + "]";
      if (f.get(l, "class", w) != "DirectionalLight") unsupported(f.name(), w + " is not a DirectionalLight");
      const InputJson& r = f.get(l, "Rotation", w);
      const std::array<double, 3> rot{f.number(f.get(r, "Pitch", w + ".Rotation"), w + ".Rotation.Pitch"),
                                      f.number(f.get(r, "Yaw", w + ".Rotation"), w + ".Rotation.Yaw"),
                                      f.number_or(r, "Roll", 0.0, w + ".Rotation")};
      const Vec3 to_light = targets::to_light_from_unreal_rotator(rot);
      if (const InputJson* fw = f.find(l, "forward")) agree_vec(f, f.vec(*fw, w + ".forward"), -1.0 * to_light, w + ".forward");
      const double radius = 0.5 * f.number_or(l, "LightSourceAngle", 0.0, w) / kDegrees;
      out.lights.push_back(light_of(to_light, f.rgb(f.get(l, "LightColor", w), w + ".LightColor", true),
                                    f.number(f.get(l, "Intensity", w), w + ".Intensity"), radius));
    }
  }
}

void read_godot(const Fields& f, const InputJson& j, TargetFile& out) {
  const InputJson& sh = f.get(j, "sh", "");
  if (!sh.is_array() || sh.size() != 9) bad(f.name(), "sh must hold 9 colours");
  for (std::size_t i = 0; i < 9; ++i) {
    const auto c = f.rgb(sh[i], "sh[" + std::to_string(i) + "]", true);
    for (std::size_t ch = 0; ch < 3; ++ch) out.numbers(static_cast<int>(i), static_cast<int>(ch)) = c[ch];
  }
  if (const InputJson* lights = array_or_null(f, j, "lights", "")) {
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const InputJson& l = (*lights)[i];
      const std::string w = "lights[" + std::to_string(i) + "]";
      if (f.get(l, "class", w) != "DirectionalLight3D") unsupported(f.name(), w + " is not a DirectionalLight3D");
      const auto r = f.numbers(f.get(l, "rotation_degrees", w), 3, w + ".rotation_degrees");
      const Vec3 to_light = targets::to_light_from_godot_euler({r[0], r[1], r[2]});
      if (const InputJson* z = f.find(l, "basis_z")) agree_vec(f, f.vec(*z, w + ".basis_z"), to_light, w + ".basis_z");
      const auto color = srgb_decoded(f.rgb(f.get(l, "light_color", w), w + ".light_color", true));
      const double radius = 0.5 * f.number_or(l, "light_angular_distance", 0.0, w) / kDegrees;
      out.lights.push_back(light_of(to_light, color, f.number(f.get(l, "light_energy", w), w + ".light_energy"), radius));
    }
  }
}

void read_babylon(const Fields& f, const InputJson& j, TargetFile& out) {
  out.numbers = f.rows(f.get(j, "sphericalHarmonics", ""), 2, 3, "sphericalHarmonics");
  if (const InputJson* lights = array_or_null(f, j, "lights", "")) {
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const InputJson& l = (*lights)[i];
      const std::string w = "lights[" + std::to_string(i) + "]";
      const InputJson& type = f.get(l, "type", w);
      if (type != 1) unsupported(f.name(), w + " has type " + type.dump() + "; verify compares DirectionalLights (type 1)");
      const Vec3 travel = f.unit(f.get(l, "direction", w), w + ".direction");
      const InputJson* diffuse = f.find(l, "diffuse");
      const auto c = diffuse ? f.rgb(*diffuse, w + ".diffuse") : std::array{1.0, 1.0, 1.0};
      out.lights.push_back(light_of(-1.0 * travel, c, f.number_or(l, "intensity", 1.0, w), f.number_or(l, "radius", 0.0, w)));
    }
  }
}

void read_directx(const Fields& f, const InputJson& j, TargetFile& out) {
  const char* channels[3] = {"R", "G", "B"};
  const InputJson& r = f.get(j, "R", "");
  const std::size_t n = r.is_array() ? r.size() : 0;
  const int order = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  if (order < 2 || order > 6 || static_cast<std::size_t>(order * order) != n) {
    bad(f.name(), "R must hold order^2 numbers for a DirectXMath order of 2 .. 6");
  }
  if (const InputJson* o = f.find(j, "order"); o && *o != order) {
    bad(f.name(), "order is " + o->dump() + " but R holds " + std::to_string(n) + " numbers");
  }
  out.numbers = sh::ShCoeffs(order - 1, 3);
  for (int ch = 0; ch < 3; ++ch) {
    const auto x = f.numbers(f.get(j, channels[ch], ""), n, channels[ch]);
    for (std::size_t i = 0; i < n; ++i) out.numbers(static_cast<int>(i), ch) = x[i];
  }
  if (const InputJson* lights = array_or_null(f, j, "lights", "")) {
    for (std::size_t i = 0; i < lights->size(); ++i) {
      const InputJson& l = (*lights)[i];
      const std::string w = "lights[" + std::to_string(i) + "]";
      const InputJson* e = f.find(l, "irradiance");
      const InputJson* e_pi = f.find(l, "irradiance_over_pi");
      if ((e == nullptr) == (e_pi == nullptr)) bad(f.name(), w + " must hold one of irradiance and irradiance_over_pi");
      const bool over_pi = e_pi != nullptr;
      if (out.over_pi && *out.over_pi != over_pi) bad(f.name(), "the lights mix irradiance and irradiance_over_pi");
      out.over_pi = over_pi;
      const auto c = f.rgb(over_pi ? *e_pi : *e, w + (over_pi ? ".irradiance_over_pi" : ".irradiance"));
      out.lights.push_back(light_of(f.unit(f.get(l, "direction", w), w + ".direction"), c, 1.0,
                                    f.number_or(l, "angular_radius", 0.0, w)));
    }
  }
}

}  // namespace shbake::io::target_fields
