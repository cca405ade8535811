// SPDX-License-Identifier: MIT
// The SH coefficient file (formats/sh-coefficients.schema.json): writing and reading.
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

#include "core/cancel.h"
#include "core/colorimetry.h"
#include "core/mat3.h"
#include "sh/coeffs.h"

namespace shbake::io {

inline constexpr const char* kCoeffFormat = "shbake.sh-coefficients";
inline constexpr int kCoeffSchemaVersion = 1;

struct ColorSpaceRecord {
  std::string working = "lin_rec709";  ///< canonical name of the working space
  std::string input;         ///< the input's colour space (see io/color.h for the names)
  std::string input_source;  ///< "flag", "oiio:ColorSpace metadata", "chromaticities
                             ///< attribute" or "format default"
  std::string conversion = "none";  ///< what was applied: "none", "matrix" or "ocio"
  // Optional in the schema (added with colour management; io/color.h fills them all).
  std::string config = "built-in";         ///< "built-in" or the config file (portable_path)
  std::string config_source = "built-in";  ///< "built-in", "--ocio-config" or "$OCIO"
  std::string file_color_space;  ///< the file's oiio:ColorSpace as found; empty when none
  std::optional<Primaries> chromaticities;  ///< the file's attribute, when it chose `input`
  std::optional<Mat3> matrix;               ///< working = matrix * input, for "matrix"
  std::vector<std::string> ocio_ops;        ///< the OpenColorIO transforms, for "ocio"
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
  // Optional (written when set): how the channels and rows were read (io/image_reader.h).
  std::string channel_model;   ///< "rgb", "xyz", "luminance-chroma", "grey", "first-three"
  std::uint64_t integer_divisor = 0;  ///< integer channels: the divisor applied; 0: float
  /// What R, G, B were divided by for a Radiance file's EXPOSURE/COLORCORR lines (1, 1, 1:
  /// nothing, and not recorded).
  std::array<double, 3> value_divisor{1.0, 1.0, 1.0};
  int orientation = 1;         ///< the stored rows' orientation applied (EXIF 1..8)
  std::vector<FaceFileRecord> faces;  ///< the six files of the faces layout, else empty
};

struct ProjectionRecord {
  std::int64_t texels = 0;     ///< texels with a non-zero solid angle
  double solid_angle_sum = 0;  ///< sum of their solid angles (4 pi for a complete layout)
  std::int64_t negative_values = 0;
  std::string negative_policy = "keep";
  std::string nonfinite_policy = "error";
  std::int64_t nonfinite_values = 0;
  /// How the quadrature was summed (of the degrees <= exact_lmax when grid is "latlong"):
  /// "per-texel", "separable" or "row-kernel"; empty (not written) in files from before the
  /// field existed.
  std::string method;
  // Optional (quality settings, envmap/quality.h); empty / 0 when not recorded.
  std::string quality{};       ///< "reference" (auto as it resolved), or another version's name as read
  std::string grid{};          ///< "source" (the layout's own texels) or "latlong" (reduced)
  int grid_width = 0;          ///< size of the grid integrated
  int grid_height = 0;
  int max_resolution = 0;      ///< --max-resolution when given
  int exact_lmax = -1;         ///< degrees <= this integrated from every texel; -1 unrecorded
};

/// One rotation of the frame: applied to texel directions after --axes (`project
/// --rotation`) or to the coefficients (`shbake rotate`); both give coefficients of the
/// same environment in coordinates w' = matrix w.
struct RotationStep {
  std::string spec;        ///< as given, e.g. "zyz-deg:10,20,30"
  Mat3 matrix;             ///< orthogonal, row-major, w' = matrix w
  std::string applied_by;  ///< "project" or "rotate"
  std::string method;      ///< "texel directions", "zxzxz", "ivanic-ruedenberg" or "signed permutation"
};

struct CoeffDocument {
  std::string kind = "radiance";
  std::vector<std::string> channels{"R", "G", "B"};
  sh::ShCoeffs coeffs{0, 3};
  std::string axes = "x,y,z";  ///< the --axes frame the directions were expressed in
  /// Q: after the --axes permutation A, directions were re-expressed as w' = Q A w
  /// (convention.frame.rotation). Absent when Q A is itself a signed permutation, which
  /// is then recorded in `axes` alone.
  std::optional<Mat3> frame_rotation;
  std::vector<RotationStep> rotations;  ///< every rotation applied, in order
  ColorSpaceRecord color_space;
  std::optional<SourceRecord> source;
  std::optional<ProjectionRecord> projection;
};

/// Serialises a document, ending in a newline. Throws Cancelled (polled per coefficient
/// row) once `cancel` is set.
std::string format_coeff_json(const CoeffDocument& doc, const CancelToken& cancel = {});

/// Parses and checks a coefficient file, including the optional records (source,
/// projection, frame rotation, rotations) so that a rewritten file keeps them. `name` is
/// used in error messages. Throws Error(invalid_input) naming the file and the offending
/// field, Cancelled (polled per value read) once `cancel` is set.
CoeffDocument parse_coeff_json(std::string_view text, const std::string& name,
                               const CancelToken& cancel = {});

/// Relative paths as given; absolute ones reduced to their file name (outputs must not
/// carry machine paths).
std::string portable_path(const std::string& path);

}  // namespace shbake::io
