// SPDX-License-Identifier: MIT
// From an environment map or a radiance coefficient file to irradiance: E_lm = A_l L_lm
// (or E_lm / pi), an optional window, the Ramamoorthi-Hanrahan matrices and, for maps,
// optional extraction of compact bright sources as analytic lights.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bake/irradiance_check.h"
#include "bake/project_map.h"
#include "core/axes.h"
#include "core/parallel.h"
#include "envmap/sun.h"
#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "io/shader_text.h"
#include "sh/window.h"
#include "targets/targets.h"

namespace shbake::bake {

struct IrradianceOptions {
  int lmax = 2;
  Axes axes;                 ///< frame of map inputs (coefficient files keep their own)
  Exec exec;
  bool divide_by_pi = false; ///< write E / pi (kind irradiance_over_pi) instead of E
  sh::WindowSpec window;
  /// Extract compact bright sources as analytic lights (maps only; envmap/sun.h).
  std::optional<envmap::SunOptions> sun;
  /// Estimate the written irradiance's error against the map's own while projecting
  /// (maps only; bake/irradiance_check.h), into document.error_estimate.
  std::optional<ErrorCheckOptions> check = ErrorCheckOptions{};
};

struct IrradianceBake {
  io::IrradianceDocument document;
  /// L_lm after the window (and sun removal): what engine targets convert from.
  sh::ShCoeffs radiance{0, 3};
  envmap::TexelReport texels;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;  ///< how the map was read (the layout chosen and why)
};

/// Projects the map at input.path (bake::project_map) and derives the irradiance. With
/// options.sun the map is read a second time (streaming both times): pass 1 projects it and
/// measures the median luminance and flux, pass 2 finds the sources; their texels are then
/// subtracted from the projection (the removed texels count as zero radiance) and each
/// becomes a light of the document. With options.check the (first) pass also sums the
/// texels for the error estimate of the result, SH and lights, against the whole map.
IrradianceBake irradiance_from_map(const MapInput& input, const IrradianceOptions& options);

/// The irradiance of a map already projected (at any lmax >= options.lmax; higher degrees
/// are dropped), with the records of its document: what irradiance_from_map gives without
/// reading the map again. Scene bakes project each environment once and derive this from
/// it. options.sun and options.axes are not used (the projection fixed the frame).
IrradianceBake irradiance_from_projection(const ProjectedMap& map, const IrradianceOptions& options);

/// irradiance_from_map with options.sun set (exposed for tests).
IrradianceBake irradiance_with_sun(const MapInput& input, const IrradianceOptions& options,
                                   const envmap::ProjectOptions& project);

/// Irradiance from the radiance coefficient file at `path` (io::parse_coeff_json). Its
/// kind must be radiance and its lmax at least options.lmax (higher degrees are dropped).
/// Throws Error(invalid_input) naming the file otherwise, Error(invalid_argument) when
/// options ask for what needs a map (sun extraction, --axes).
IrradianceBake irradiance_from_coeff_file(const std::string& path, const IrradianceOptions& options);

/// The shared last stage: window, irradiance, matrices, window record. `radiance` holds L_lm
/// of the map (or its residual after sun extraction) at options.lmax. Returns the windowed
/// radiance, from which the matrices and engine targets are built.
///
/// The non-negative fit (window kind nonnegative_fit, sh/nonneg_fit.h) works on the
/// irradiance E_lm = A_l L_lm (E / pi with divide_by_pi), coefficient by coefficient, and
/// only in the bands an irradiance can have (l = 0, 1 and even l; A_l = 0 for odd l >= 3,
/// whose E_lm stay 0). The radiance returned is the one whose irradiance is the fit,
/// L'_lm = E'_lm / A_l, in those bands, and the map's L_lm in the odd bands l >= 3, which
/// no irradiance sees; L' itself need not be >= 0, only its irradiance is. The window
/// record then has no weights: name, applied, min_before, min_after, rms_change.
sh::ShCoeffs finish_irradiance(const sh::ShCoeffs& radiance, const IrradianceOptions& options,
                               io::IrradianceDocument& doc);

struct TargetRequest {
  targets::Target target = targets::Target::native;
  std::optional<Axes> axes;  ///< replaces the target's preset frame (base -> engine)
};

/// Checks option mixes before any work is done, with the errors output_text and shader_text
/// would give (Error(invalid_argument)): --axes with an engine target, --target-axes with
/// native, an lmax the target cannot hold, --divide-by-pi for a fixed quantity, a shader
/// above lmax 2; and Error(unsupported) for the non-negative fit above
/// sh::kMaxNonNegativeFitLmax.
void check_request(const IrradianceOptions& options, const TargetRequest& request, bool shader);

/// The engine numbers for `request` (targets::convert on the bake's radiance and lights).
targets::EngineData engine_data(const IrradianceBake& bake, const IrradianceOptions& options,
                                const TargetRequest& request);

/// What an engine file names its light or probe: the stem of the input coefficient file,
/// else of the map, else "environment".
std::string target_label(const io::IrradianceDocument& doc);

/// The primary output: the irradiance JSON for the native target, else the engine file
/// (io/target_json.h). Throws Error(invalid_argument) for option mixes the target refuses.
std::string output_text(const IrradianceBake& bake, const IrradianceOptions& options,
                        const TargetRequest& request);

/// A GLSL or HLSL snippet evaluating what `request`'s target evaluates (io/shader_text.h).
/// Throws Error(invalid_argument) above lmax 2.
std::string shader_text(const IrradianceBake& bake, const IrradianceOptions& options,
                        const TargetRequest& request, io::ShaderLanguage language);

}  // namespace shbake::bake
