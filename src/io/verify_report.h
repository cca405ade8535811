// SPDX-License-Identifier: MIT
// The report of `shbake verify` (formats/verify.schema.json): the data, and its JSON and
// text forms. Filled by bake::verify_map (bake/verify.h, which defines every quantity).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/mat3.h"
#include "core/vec3.h"
#include "io/coeff_json.h"

namespace shbake::io {

inline constexpr const char* kVerifyFormat = "shbake.verify";
inline constexpr int kVerifySchemaVersion = 1;

using Rgb3 = std::array<double, 3>;

/// The coefficient or irradiance file that was checked.
struct VerifiedFile {
  std::string path;    ///< as given when relative; only the file name when absolute
  std::string sha256;
  std::string format;  ///< kCoeffFormat, kIrradianceFormat or kTargetFormat
  std::string target;  ///< engine-target files: the target (else empty)
  std::optional<bool> provenance;  ///< engine-target files: whether it carries shbake's record
  std::string kind;    ///< radiance, irradiance or irradiance_over_pi
  int lmax = 0;
  std::string axes = "x,y,z";
  std::optional<Mat3> frame_rotation;
  std::string window;       ///< irradiance files: the window's name
  int lights = 0;           ///< irradiance files: analytic lights added to the SH
  std::optional<bool> source_matches;  ///< its source.sha256 equals the map's (absent: no record)
};

/// Radiance error over the map's texels, solid-angle weighted (radiance files only).
struct RadianceErrorRecord {
  Rgb3 rms_error{};     ///< sqrt(sum (L - f)^2 dOmega / sum dOmega)
  Rgb3 map_rms{};       ///< sqrt(sum L^2 dOmega / sum dOmega)
  Rgb3 rms_relative{};  ///< rms_error / map_rms (0 when the map is black)
};

/// Irradiance error over a Fibonacci sphere of normals against brute force.
struct IrradianceErrorRecord {
  int normals = 0;
  double relative_floor = 0;  ///< relative errors divide by max(E_ref, floor * peak)
  Rgb3 peak{};                ///< max over the normals of E_ref
  Rgb3 max_relative{};
  Rgb3 mean_relative{};
  Rgb3 max_over_peak{};       ///< max |E - E_ref| / peak
  std::array<Vec3, 3> worst_direction{};  ///< where max_relative is reached (file frame)
  std::int64_t floored = 0;   ///< normal-channel pairs whose E_ref is below floor * peak
  // The brute-force reference (envmap/irradiance_reference.h).
  int reference_columns = 0;  ///< leaf cells
  int reference_rows = 0;
  std::int64_t reference_occupied = 0;
  double reference_bound = 0;  ///< max over normals and channels of bound / max(E_ref, floor * peak)
};

struct MinimumRecord {
  Rgb3 value{};
  std::array<Vec3, 3> direction{};  ///< file frame
};

struct VerifyDocument {
  SourceRecord map;
  ProjectionRecord projection;
  ColorSpaceRecord color_space;  ///< how the map was read
  VerifiedFile file;
  std::optional<RadianceErrorRecord> radiance;
  IrradianceErrorRecord irradiance;
  std::optional<MinimumRecord> radiance_minimum;    ///< radiance files, lmax <= 128
  std::optional<MinimumRecord> irradiance_minimum;  ///< SH part, irradiance units, lmax <= 128
  /// |c - p| / |p| per channel over every coefficient, p the map's own projection at the
  /// file's lmax and in its frame (for irradiance files A_l p, / pi for irradiance_over_pi).
  Rgb3 projection_difference{};
};

/// Serialises a report as JSON, ending in a newline (deterministic).
std::string format_verify_json(const VerifyDocument& doc);

/// The same for people: a few header lines and a per-channel table.
std::string format_verify_text(const VerifyDocument& doc);

}  // namespace shbake::io
