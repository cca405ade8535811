// SPDX-License-Identifier: MIT
// The irradiance file (formats/irradiance.schema.json): E_lm = A_l L_lm (or E_lm / pi), the
// Ramamoorthi-Hanrahan matrices, the window record and any analytic lights, with the same
// convention, colour-space, source and tool records as the coefficient file.
//
// Output is deterministic: keys in a fixed order, numbers printed as the shortest decimal
// that reads back to the same double, no timestamps and no absolute paths.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.h"
#include "envmap/light.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"
#include "sh/irradiance.h"

namespace shbake::io {

inline constexpr const char* kIrradianceFormat = "shbake.irradiance";
inline constexpr int kIrradianceSchemaVersion = 1;

/// kind "irradiance": E; kind "irradiance_over_pi": E / pi, the radiance a Lambertian
/// surface of albedo 1 reflects.
inline constexpr const char* kKindIrradiance = "irradiance";
inline constexpr const char* kKindIrradianceOverPi = "irradiance_over_pi";

/// The window, or the non-negative fit (name nonnegative-fit), and what it changed.
struct WindowRecord {
  std::string name = "none";      ///< none|hann|lanczos|gaussian|sinc4|nonnegative|nonnegative-fit
  std::string family;             ///< the family searched by nonnegative ("sinc4")
  std::optional<double> width;    ///< hann, lanczos, sinc4, nonnegative
  std::optional<double> strength; ///< gaussian
  bool applied = false;           ///< false for none, or nonnegative(-fit) when nothing was needed
  /// h_l for l = 0 .. lmax; empty for nonnegative-fit, which changes coefficients one by one.
  std::vector<double> weights;
  std::vector<double> min_before; ///< per channel: minimum over the sphere without window
  std::vector<double> min_after;  ///< per channel: minimum with the window
  std::vector<double> rms_change; ///< per channel: RMS over the sphere of the change
};

/// The file's "lights" entries: the math layer's record (envmap/light.h).
using LightRecord = envmap::LightRecord;

struct SunExtractionRecord {
  double threshold_ratio = 0;
  double min_flux_fraction = 0;
  double max_solid_angle_fraction = 0;
  std::array<double, 3> luminance_weights{};
  double median_luminance = 0;  ///< solid-angle weighted, from a histogram (1/64 octave bins)
  double threshold = 0;         ///< luminance above which texels are candidates
  double total_flux = 0;        ///< sum of luminance x solid angle over the map
  std::int64_t candidate_texels = 0;
  std::int64_t components = 0;  ///< connected groups of candidate texels
};

/// The written irradiance against the map's own, estimated while projecting
/// (bake/irradiance_check.h defines every figure).
struct ErrorEstimateRecord {
  int normals = 0;
  std::int64_t blocks = 0;
  int block_size = 0;             ///< texels a side of a block
  double relative_floor = 0;
  std::array<double, 3> luminance_weights{};  ///< the figures are of the luminance
  double mean_relative = 0;
  double max_relative = 0;
  double max_over_peak = 0;
  std::vector<double> minimum;    ///< the SH part's minimum per channel (empty: not searched)
  double threshold = 0;           ///< on the largest mean_relative
  bool misleads = false;          ///< mean above threshold, or a negative minimum
};

/// Provenance of a coefficient-file input.
struct InputRecord {
  std::string path;  ///< as given if relative, else the file name
  std::string sha256;
  std::string format;
  std::string kind;
};

struct IrradianceDocument {
  std::string kind = kKindIrradiance;
  std::vector<std::string> channels{"R", "G", "B"};
  sh::ShCoeffs coeffs{0, 3};
  std::vector<sh::Mat4> matrices;  ///< one per channel when lmax >= 2, else empty
  std::string axes = "x,y,z";
  std::optional<Mat3> frame_rotation;   ///< as in CoeffDocument
  std::vector<RotationStep> rotations;  ///< as in CoeffDocument
  ColorSpaceRecord color_space;
  std::optional<SourceRecord> source;
  std::optional<ProjectionRecord> projection;
  std::optional<InputRecord> input;
  WindowRecord window;
  std::optional<SunExtractionRecord> sun_extraction;
  std::vector<LightRecord> lights;
  std::optional<ErrorEstimateRecord> error_estimate;  ///< maps only
};

/// Serialises a document, ending in a newline. Throws Error(internal) on non-finite numbers
/// or inconsistent sizes, Cancelled (polled per coefficient row) once `cancel` is set.
std::string format_irradiance_json(const IrradianceDocument& doc, const CancelToken& cancel = {});

/// Parses a native irradiance file: kind, channels, coefficients, convention (frame),
/// colour space, source, projection, rotations (checked as parse_coeff_json checks them),
/// the window's name and `applied`, and every light (all fields). `matrices` are not read:
/// they are the l <= 2 part of the coefficients. `name` is used in error messages. Throws
/// Error(invalid_input) naming the file and the offending field, including for engine
/// target files (format shbake.irradiance-target), which hold another convention;
/// Cancelled (polled per value read) once `cancel` is set.
IrradianceDocument parse_irradiance_json(std::string_view text, const std::string& name,
                                         const CancelToken& cancel = {});

/// True if `text` is a JSON object whose "format" is kIrradianceFormat (never throws).
bool is_irradiance_json(std::string_view text) noexcept;

}  // namespace shbake::io
