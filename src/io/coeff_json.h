// SPDX-License-Identifier: MIT
// The SH coefficient file (formats/sh-coefficients.schema.json): writing and reading.
//
// Output is deterministic: keys in a fixed order, numbers printed as the shortest decimal
// that reads back to the same double, no timestamps and no absolute paths.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sh/coeffs.h"

namespace shbake::io {

inline constexpr const char* kCoeffFormat = "shbake.sh-coefficients";
inline constexpr int kCoeffSchemaVersion = 1;

struct ColorSpaceRecord {
  std::string working = "lin_rec709";  ///< the working space the coefficients are in
  std::string input;                   ///< the input's colour space
  std::string input_source;            ///< where `input` came from: flag, metadata, ...
  std::string conversion = "none";     ///< what was applied between them
};

struct FaceFileRecord {
  std::string path;  ///< as SourceRecord::path
  std::string sha256;
};

struct SourceRecord {
  std::string path;    ///< as given when relative; only the file name when absolute
  std::string sha256;
  int width = 0;
  int height = 0;
  int subimage = 0;
  std::string layout;          ///< e.g. "latlong"
  std::string layout_source;   ///< "flag", "envmap attribute", "aspect ratio", "input files"
  std::string cube_convention; ///< "openexr" or "gl" for strips and faces, else empty
  std::string channels;        ///< channel mapping, e.g. "R,G,B"
  std::vector<FaceFileRecord> faces;  ///< the six files of the faces layout, else empty
};

struct ProjectionRecord {
  std::int64_t texels = 0;     ///< texels with a non-zero solid angle
  double solid_angle_sum = 0;  ///< sum of their solid angles (4 pi for a complete layout)
  std::int64_t negative_values = 0;
  std::string negative_policy = "keep";
  std::string nonfinite_policy = "error";
  std::int64_t nonfinite_values = 0;
};

struct CoeffDocument {
  std::string kind = "radiance";
  std::vector<std::string> channels{"R", "G", "B"};
  sh::ShCoeffs coeffs{0, 3};
  std::string axes = "x,y,z";  ///< the --axes frame the directions were expressed in
  ColorSpaceRecord color_space;
  std::optional<SourceRecord> source;
  std::optional<ProjectionRecord> projection;
};

/// Serialises a document, ending in a newline.
std::string format_coeff_json(const CoeffDocument& doc);

/// Parses and checks a coefficient file. `name` is used in error messages.
/// Throws Error(invalid_input) naming the file and the offending field.
CoeffDocument parse_coeff_json(std::string_view text, const std::string& name);

/// Relative paths as given; absolute ones reduced to their file name (outputs must not
/// carry machine paths).
std::string portable_path(const std::string& path);

}  // namespace shbake::io
