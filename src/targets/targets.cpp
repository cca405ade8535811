// SPDX-License-Identifier: MIT
#include "targets/targets.h"

#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "sh/irradiance.h"
#include "targets/frame.h"

namespace shbake::targets {
namespace {

// Exact l <= 2 polynomial constants (formats/conventions.md): 1/(2 sqrt(pi)),
// sqrt(3/(4 pi)), (1/2) sqrt(15/pi), (1/4) sqrt(5/pi), (1/4) sqrt(15/pi).
constexpr double kY0 = 0.28209479177387814347;
constexpr double kY1 = 0.48860251190291992159;
constexpr double kY2a = 1.0925484305920790705;
constexpr double kY20 = 0.31539156525252000603;
constexpr double kY22 = 0.54627421529603953527;

const std::vector<TargetInfo>& table() {
  static const std::vector<TargetInfo> t = {
      {Target::native, "native", "x,y,z", "shbake's frame (OpenEXR envmap, or --axes)",
       "E_lm = A_l L_lm (or E_lm / pi), real SH without Condon-Shortley phase",
       "E(n) (or E(n) / pi)", false, sh::kMaxLmax, true, false, false},
      {Target::three, "three", "z,y,-x",
       "three.js world: right-handed, +Y up; equirectUv u = atan(z, x)/(2 pi) + 1/2",
       "radiance L_lm (SphericalHarmonics3, no Condon-Shortley phase), flat [i][rgb]",
       "E(n) by shGetIrradianceAt", false, 2, false, false, false},
      {Target::unity, "unity", "z,y,x",
       "Unity world: left-handed, +Y up; Skybox/Panoramic u = 1/2 - atan2(z, x)/(2 pi)",
       "pre-scaled E/pi: p_i L_lm (SphericalHarmonicsL2, channel-major sh[rgb, i])",
       "E(n)/pi by ShadeSH9 on the unity_SH* constants", false, 2, false, false, true},
      {Target::unreal, "unreal", "-x,-z,y",
       "Unreal world: left-handed, +Z up; long-lat import u = (1 + atan2(x, -y)/pi)/2",
       "radiance L_lm with the Condon-Shortley phase (FSHVectorRGB3)",
       "E(n)/pi by GetSkySHDiffuse on SkyIrradianceEnvironmentMap", true, 2, false, false, true},
      {Target::godot, "godot", "x,y,z",
       "Godot world: right-handed, +Y up; sky panorama u = atan(x, -z)/(2 pi)",
       "L_lm / pi (LightmapGI probe sh, no Condon-Shortley phase)",
       "E(n)/pi by the lightmap-capture shader", false, 2, false, false, true},
      {Target::babylon, "babylon", "z,y,-x",
       "glTF frame as imported by Babylon.js: right-handed, +Y up, u = atan(z, x)/(2 pi) + 1/2",
       "A_l L_lm / pi with the Condon-Shortley phase (SphericalHarmonics.FromArray order)",
       "E(n)/pi by preScaleForRendering and the PBR harmonics shader", true, 2, false, false, true},
      {Target::gltf, "gltf", "z,y,-x",
       "glTF: right-handed, +Y up; glTF-IBL-Sampler panorama u = atan(z, x)/(2 pi) + 1/2",
       "irradiance A_l L_lm with the Condon-Shortley phase (EXT_lights_image_based)",
       "E(n)/pi after Babylon's loader divides by pi", true, 2, false, false, true},
      {Target::filament, "filament", "x,y,z",
       "Filament world after cmgen's default mirror: right-handed, +Y up",
       "pre-scaled E/pi: p_i L_lm (IndirectLight::irradiance, cmgen sh.txt)",
       "E(n)/pi by Irradiance_SphericalHarmonics", false, 2, false, true, true},
      {Target::directx, "directx", "x,y,z", "the caller's frame (shbake's frame, or --axes)",
       "E_lm (or E_lm / pi) with the Condon-Shortley phase, separate R, G, B arrays",
       "E(n) (or E(n)/pi) as XMSHDot(XMSHEvalDirection(n), E)", true, 5, true, false, false},
  };
  return t;
}

int band_of(int i) { return sh::degree_of_index(i); }
int order_of(int i) {
  const int l = band_of(i);
  return i - l * (l + 1);
}
double cs_sign(int i) { return order_of(i) % 2 != 0 ? -1.0 : 1.0; }

}  // namespace

const std::vector<TargetInfo>& all_targets() noexcept { return table(); }

const WordTable<Target>& target_words() {
  static const WordTable<Target> words = [] {
    WordTable<Target> w;
    for (const TargetInfo& t : table()) w.emplace_back(std::string(t.name), t.target);
    return w;
  }();
  return words;
}

const WordTable<Target>& engine_target_words() {
  static const WordTable<Target> words = [] {
    WordTable<Target> w;
    for (const TargetInfo& t : table()) {
      if (t.target != Target::native) w.emplace_back(std::string(t.name), t.target);
    }
    return w;
  }();
  return words;
}

const TargetInfo& target_info(Target t) noexcept {
  return table()[static_cast<std::size_t>(t)];
}

std::array<double, 9> polynomial_constants() noexcept {
  return {kY0, kY1, kY1, kY1, kY2a, kY2a, kY20, kY2a, kY22};
}

std::array<double, 9> prescale_over_pi() noexcept {
  const auto k = polynomial_constants();
  std::array<double, 9> p{};
  const double a_over_pi[3] = {1.0, 2.0 / 3.0, 0.25};
  for (int i = 0; i < 9; ++i) p[static_cast<std::size_t>(i)] = k[static_cast<std::size_t>(i)] * a_over_pi[band_of(i)];
  return p;
}

double engine_factor(Target t, int i, bool divide_by_pi) {
  const int l = band_of(i);
  const double al = sh::lambert_coefficients(l)[static_cast<std::size_t>(l)];
  const double over_pi = 1.0 / kPi;
  const double scale = divide_by_pi ? over_pi : 1.0;
  switch (t) {
    case Target::native: return al * scale;
    case Target::three: return 1.0;
    case Target::unity:
    case Target::filament:
      if (l > 2) throw Error(ErrorKind::internal, "engine_factor: unity and filament hold l <= 2");
      return prescale_over_pi()[static_cast<std::size_t>(i)];
    case Target::unreal: return cs_sign(i);
    case Target::godot: return over_pi;
    case Target::babylon: return cs_sign(i) * al * over_pi;
    case Target::gltf: return cs_sign(i) * al;
    case Target::directx: return cs_sign(i) * al * scale;
  }
  return 1.0;
}

sh::ShCoeffs irradiance_from_engine(Target t, const sh::ShCoeffs& numbers, bool divide_by_pi) {
  const std::vector<double> a = sh::lambert_coefficients(numbers.lmax());
  sh::ShCoeffs e(numbers.lmax(), numbers.channels());
  for (int i = 0; i < numbers.size(); ++i) {
    const double al = a[static_cast<std::size_t>(band_of(i))];
    if (al == 0.0) continue;  // E_lm = 0 whatever the engine stores
    const double factor = engine_factor(t, i, divide_by_pi);
    for (int ch = 0; ch < numbers.channels(); ++ch) e(i, ch) = al * (numbers(i, ch) / factor);
  }
  return e;
}

EngineData convert(Target t, const TargetInput& in, const std::optional<Axes>& override_axes) {
  const TargetInfo& info = target_info(t);
  const int lmax = in.radiance.lmax();
  if (lmax > info.max_lmax) {
    throw Error(ErrorKind::invalid_argument,
                "--target " + std::string(info.name) + " holds lmax <= " +
                    std::to_string(info.max_lmax) + ", not " + std::to_string(lmax));
  }
  if (t == Target::directx && lmax < 1) {
    throw Error(ErrorKind::invalid_argument,
                "--target directx: DirectXMath SH orders are 2..6 bands, i.e. lmax 1..5");
  }
  if (in.divide_by_pi && !info.honours_divide_by_pi) {
    throw Error(ErrorKind::invalid_argument,
                "--divide-by-pi: the " + std::string(info.name) + " target's quantity is fixed (" +
                    std::string(info.quantity) + ")");
  }
  EngineData out;
  out.target = t;
  const Axes preset = override_axes ? *override_axes : Axes::parse(info.preset_axes);
  const Axes current = Axes::parse(in.axes);
  const bool keeps_frame = t == Target::native || t == Target::directx;
  const Axes base_to_engine = keeps_frame && !override_axes ? current : preset;
  out.frame_axes = base_to_engine.to_string();
  out.handedness = base_to_engine.determinant();
  // current -> engine = (base -> engine) (base -> current)^T.
  out.frame = axes_matrix(base_to_engine) * transpose(axes_matrix(current));
  const bool identity = out.frame == Mat3::identity();
  const sh::ShCoeffs l = identity ? in.radiance : change_frame(in.radiance, out.frame);
  for (auto light : in.lights) {
    light.direction = out.frame * light.direction;
    out.lights.push_back(light);
  }

  const int stored_lmax = info.max_lmax == 2 ? 2 : lmax;
  sh::ShCoeffs c(stored_lmax, l.channels());
  for (int i = 0; i < l.size(); ++i) {
    const double factor = engine_factor(t, i, in.divide_by_pi);
    for (int ch = 0; ch < l.channels(); ++ch) c(i, ch) = factor * l(i, ch);
  }
  out.coeffs = c;
  out.radiance = l;
  out.scale = (info.evaluates_over_pi || (info.honours_divide_by_pi && in.divide_by_pi)) ? 1.0 / kPi : 1.0;
  return out;
}

ShaderData shader_data(const EngineData& data) {
  const sh::ShCoeffs& l = data.radiance;
  if (l.lmax() > 2) {
    throw Error(ErrorKind::invalid_argument,
                "--shader: snippets hold the l <= 2 irradiance (9 coefficients); use --lmax 2 or less");
  }
  if (l.channels() != 3) throw Error(ErrorKind::internal, "shader_data: three channels expected");
  ShaderData out;
  const std::vector<double> a = sh::lambert_coefficients(2);
  const auto k = polynomial_constants();
  for (int c = 0; c < 3; ++c) {
    out.matrices[static_cast<std::size_t>(c)] = sh::irradiance_matrix(l, c, data.scale);
    for (int i = 0; i < l.size(); ++i) {
      out.polynomial[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] =
          data.scale * a[static_cast<std::size_t>(band_of(i))] * k[static_cast<std::size_t>(i)] * l(i, c);
    }
  }
  for (const auto& light : data.lights) {
    std::array<double, 3> e{};
    for (std::size_t c = 0; c < 3; ++c) e[c] = data.scale * light.irradiance[c];
    out.lights.emplace_back(light.direction, e);
  }
  return out;
}

Float4x7 unity_shader_constants(const sh::ShCoeffs& s) {
  Float4x7 out{};
  for (int ch = 0; ch < 3; ++ch) {
    const auto c = static_cast<std::size_t>(ch);
    out[c] = {s(3, ch), s(1, ch), s(2, ch), s(0, ch) - s(6, ch)};
    out[c + 3] = {s(4, ch), s(5, ch), 3.0 * s(6, ch), s(7, ch)};
  }
  out[6] = {s(8, 0), s(8, 1), s(8, 2), 1.0};
  return out;
}

Float4x7 unreal_sky_irradiance_constants(const sh::ShCoeffs& v) {
  const double sqrt_pi = std::sqrt(kPi);
  const double c0 = 1.0 / (2.0 * sqrt_pi);
  const double c1 = std::sqrt(3.0) / (3.0 * sqrt_pi);
  const double c2 = std::sqrt(15.0) / (8.0 * sqrt_pi);
  const double c3 = std::sqrt(5.0) / (16.0 * sqrt_pi);
  const double c4 = 0.5 * c2;
  Float4x7 out{};
  for (int ch = 0; ch < 3; ++ch) {
    const auto c = static_cast<std::size_t>(ch);
    out[c] = {-c1 * v(3, ch), -c1 * v(1, ch), c1 * v(2, ch), c0 * v(0, ch) - c3 * v(6, ch)};
    out[c + 3] = {c2 * v(4, ch), -c2 * v(5, ch), 3.0 * c3 * v(6, ch), -c2 * v(7, ch)};
  }
  out[6] = {c4 * v(8, 0), c4 * v(8, 1), c4 * v(8, 2), 1.0};
  return out;
}

}  // namespace shbake::targets
