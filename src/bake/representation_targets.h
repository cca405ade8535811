// SPDX-License-Identifier: MIT
// Engine outputs of an irradiance representation (shbake irradiance --representation or
// --max-irradiance-error with --target).
//
// Which representations an engine holds (formats/targets.md): the lN forms, N <= the
// target's max_lmax (2 for every engine but directx), with or without a window, the
// non-negative fit or "+sun", are SH irradiance E_lm; their radiance L_lm = E_lm / A_l
// (A_l = pi, 2 pi / 3, pi / 4, never 0 for l <= 2) goes through targets::convert exactly
// as a plain irradiance bake's radiance does, with the representation's lights as the
// target's lights. Bands above N are zero (an l1 in a nine-coefficient engine format is
// the linear reconstruction exactly). l1-hazel, zh3, zh3-hallucinated and ambient-cube
// are not SH sums and no engine format holds them: they have the representation file and
// its shader snippet (io/representation_shader.h) only. native holds every
// representation (its own file).
#pragma once

#include <string>

#include "bake/irradiance.h"
#include "io/representation_json.h"
#include "io/shader_text.h"
#include "io/target_json.h"
#include "sh/representation.h"
#include "targets/targets.h"

namespace shbake::bake {

/// True when target t holds spec (see above).
bool target_holds(const sh::RepresentationSpec& spec, targets::Target t) noexcept;

struct RepresentationTarget {
  TargetRequest request;       ///< an engine target (not native) and its frame
  bool divide_by_pi = false;   ///< directx only (targets::TargetInfo::honours_divide_by_pi)
};

/// Row which.index of *which.report as a plain irradiance bake of that map would hold it:
/// the document's records from the report's projection, the window's name from the
/// representation's modifier, the lights for "+sun", and radiance L_lm = E_lm / A_l at
/// lmax N (lmax 1 for directx's l0, whose format starts at two bands). Throws
/// Error(invalid_argument) when the target does not hold the representation.
IrradianceBake representation_bake(const io::TargetRepresentation& which, targets::Target t);

/// The options bake::output_text and bake::shader_text check that bake against.
IrradianceOptions representation_options(const IrradianceBake& bake, const io::RepresentationsReport& report,
                                         const RepresentationTarget& target);

/// The engine file of the representation, its choice and measured error in the provenance
/// (io::format_target). Throws Error(invalid_argument) for what the target refuses (a
/// representation it does not hold, --axes with an engine frame, --divide-by-pi for a
/// fixed quantity).
std::string representation_target_text(const io::TargetRepresentation& which, const RepresentationTarget& target);

/// The GLSL or HLSL snippet of what the engine evaluates from that file (bake::shader_text).
std::string representation_target_shader(const io::TargetRepresentation& which, const RepresentationTarget& target,
                                         io::ShaderLanguage language);

}  // namespace shbake::bake
