// SPDX-License-Identifier: MIT
// Engine targets: the irradiance in the exact convention an engine loads (pure math on
// coefficients: frame change, sign convention, pre-scaling and layout). The derivation of
// every preset, with the engine source it was read from, is in formats/targets.md.
//
// Notation (formats/targets.md): L_U = radiance coefficients of shbake's basis (no
// Condon-Shortley phase) in the engine's frame; L_CS[i] = (-1)^m L_U[i] (the Condon-Shortley
// basis flips odd m); A_l = pi, 2 pi/3, pi/4 for l = 0, 1, 2; k_i = |Y_i| constant of the
// l <= 2 polynomial basis; p_i = k_i A_l / pi ("pre-scaled E/pi").
//
//   target    frame (base -> engine)  numbers                       engine result
//   native    --axes                  E_lm (or E_lm / pi)           E (or E/pi)
//   three     z,y,-x                  L_U, 9 x RGB, [i][rgb] flat   E  (shGetIrradianceAt)
//   unity     z,y,x                   p_i L_U, channel-major        E/pi (ShadeSH9)
//   unreal    -x,-z,y                 L_CS  (FSHVectorRGB3)         E/pi (GetSkySHDiffuse)
//   godot     x,y,z                   L_U / pi                      E/pi (lightmap probes)
//   babylon   z,y,-x                  A_l L_CS / pi (harmonics)     E/pi (preScaled path)
//   gltf      z,y,-x                  A_l L_CS (irradianceCoeff.)   E/pi after Babylon's loader
//   filament  x,y,z                   p_i L_U (cmgen sh.txt)        E/pi (Irradiance_SH)
//   directx   --axes                  E_CS (or E_CS / pi), R/G/B    E (XMSHEvalDirection dot)
//
// Engine targets other than native and directx hold degree 2 only (9 coefficients).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/axes.h"
#include "core/mat3.h"
#include "core/vec3.h"
#include "core/word_table.h"
#include "envmap/light.h"
#include "sh/coeffs.h"
#include "sh/irradiance.h"

namespace shbake::targets {

enum class Target { native, three, unity, unreal, godot, babylon, gltf, filament, directx };

struct TargetInfo {
  Target target;
  std::string_view name;
  std::string_view preset_axes;   ///< base frame -> engine frame (signed permutation)
  std::string_view frame;         ///< the engine's frame in words
  std::string_view quantity;      ///< what the written numbers are
  std::string_view evaluates_to;  ///< what the engine's shader computes from them
  bool condon_shortley = false;   ///< numbers in the Condon-Shortley sign convention
  int max_lmax = 2;               ///< highest degree the engine format holds
  bool honours_divide_by_pi = false;
  bool text_output = false;       ///< filament writes cmgen's sh.txt, the rest JSON
  bool evaluates_over_pi = false; ///< the engine's result is E/pi (native/directx: the option)
};

const TargetInfo& target_info(Target t) noexcept;
/// All targets in declaration order.
const std::vector<TargetInfo>& all_targets() noexcept;
/// The targets' names in declaration order (--target, the manifest's `targets`).
const WordTable<Target>& target_words();
/// target_words() without native: the engines' files (native is always written).
const WordTable<Target>& engine_target_words();

/// Precomputed k_i (l <= 2 polynomial constants) and p_i = k_i A_l / pi.
std::array<double, 9> polynomial_constants() noexcept;
std::array<double, 9> prescale_over_pi() noexcept;

/// What a target needs from the pipeline, all in shbake's base convention and in the frame
/// `axes` the coefficients were computed in.
struct TargetInput {
  sh::ShCoeffs radiance{0, 3};  ///< L_lm after sun removal and window, at the output lmax
  std::string axes = "x,y,z";   ///< frame of `radiance` and of the lights
  bool divide_by_pi = false;
  std::vector<envmap::LightRecord> lights;
};

/// The converted numbers.
struct EngineData {
  Target target = Target::native;
  Mat3 frame;                    ///< current frame -> engine frame
  std::string frame_axes;        ///< base frame -> engine frame, as a spec
  int handedness = 1;            ///< +1 right, -1 left (relative to the right-handed base)
  sh::ShCoeffs coeffs{0, 3};     ///< the numbers the engine stores, index-major
  std::vector<envmap::LightRecord> lights;  ///< directions in the engine frame
  sh::ShCoeffs radiance{0, 3};   ///< L_U in the engine frame (shbake's basis)
  double scale = 1.0;            ///< 1 if the engine's result is E, 1/pi if E/pi
};

/// The function the engine evaluates, for shader snippets: E_2 (times `scale`) as the
/// matrices of sh/irradiance.h and as q_i of the nine monomials
/// (1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2) per channel, plus the lights (direction and
/// scaled irradiance at normal incidence), all in the engine frame.
struct ShaderData {
  std::array<sh::Mat4, 3> matrices{};
  std::array<std::array<double, 3>, 9> polynomial{};
  std::vector<std::pair<Vec3, std::array<double, 3>>> lights;
};

/// Throws Error(invalid_argument) if data.radiance.lmax() > 2 (snippets hold l <= 2).
ShaderData shader_data(const EngineData& data);

/// Converts `in` for target t. `override_axes` replaces the preset frame (base -> engine).
/// Throws Error(invalid_argument) when in.radiance.lmax() exceeds the target's max_lmax or
/// --divide-by-pi is given for a target whose quantity is fixed.
EngineData convert(Target t, const TargetInput& in, const std::optional<Axes>& override_axes = {});

/// The factor convert() multiplies L_U[i] (engine frame) by to get the engine's number i:
/// the "numbers" column above, as one table for the conversion and its inverse. Throws
/// Error(internal) for an index the target cannot hold.
double engine_factor(Target t, int i, bool divide_by_pi);

/// The inverse of convert()'s numbers: E_lm = A_l L_U[i] in the engine frame and shbake's
/// basis (the native irradiance, not divided by pi) from the numbers the engine stores
/// (`numbers` index-major, any channels; lmax within the target's max_lmax). Exact to
/// rounding: E_i = A_l (numbers_i / engine_factor(i)); bands whose A_l is 0 (odd l > 1)
/// are 0, as convert() writes them. The base frame's coefficients are
/// change_frame(E, transpose(EngineData::frame)) (targets/frame.h).
sh::ShCoeffs irradiance_from_engine(Target t, const sh::ShCoeffs& numbers, bool divide_by_pi);

using Float4x7 = std::array<std::array<double, 4>, 7>;

/// Unity's packing of SphericalHarmonicsL2 (channels R, G, B of `s`, lmax 2) into the seven
/// shader vectors unity_SHAr, SHAg, SHAb, SHBr, SHBg, SHBb, SHC, as
/// GetShaderConstantsFromNormalizedSH does (formats/targets.md).
Float4x7 unity_shader_constants(const sh::ShCoeffs& s);

/// Unreal's packing of an FSHVectorRGB3 (channels R, G, B of `v`) into
/// SkyIrradianceEnvironmentMap[0..6], as SetupSkyIrradianceEnvironmentMapConstants does.
Float4x7 unreal_sky_irradiance_constants(const sh::ShCoeffs& v);

}  // namespace shbake::targets
