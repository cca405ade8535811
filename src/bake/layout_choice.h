// SPDX-License-Identifier: MIT
// Which environment layout an image is in: from --layout, else from the EXR envmap
// attribute (OIIO's "textureformat"), else from the image's shape. Shared by every command
// that reads a map (project, info, ...).
//
// Shapes (formats/conventions.md): latlong 2:1, cross-h 4:3, cross-v 3:4, strip-h 6:1,
// strip-v 1:6 (the OpenEXR cube), angular and mirrorball 1:1, faces = six square files.
// A shape that fits several layouts (1:1) is an error listing them; so is one that fits none.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/word_table.h"
#include "envmap/cube.h"
#include "envmap/layout.h"
#include "io/image_reader.h"

namespace shbake::bake {

enum class LayoutChoice {
  automatic,
  latlong,
  cross_h,
  cross_v,
  strip_h,
  strip_v,
  faces,
  angular,
  mirrorball,
};

/// Every choice with its name (as given to --layout and a manifest's layout, and recorded
/// in outputs), "auto" first, in the order help texts list them.
const WordTable<LayoutChoice>& layout_names();
std::string_view layout_name(LayoutChoice choice) noexcept;

struct LayoutRequest {
  LayoutChoice choice = LayoutChoice::automatic;
  envmap::CubeConvention cube_convention = envmap::CubeConvention::openexr;
  bool six_files = false;  ///< the input is six face files (only `faces` fits)
};

struct ChosenLayout {
  std::unique_ptr<envmap::Layout> layout;
  /// Why, as recorded in source.layout_source: "flag", "envmap attribute",
  /// "aspect ratio" or "input files".
  std::string source;
  /// Why, for people: "aspect ratio 2:1", "EXR envmap attribute 'CubeFace Environment'", ...
  std::string reason;
  /// The cube face convention when it matters (strips and faces), else empty.
  std::string cube_convention;
};

/// Chooses the layout of the image `path` with header `h` (for six face files, the header
/// of the first; the caller checks that the others match). Throws Error(invalid_input)
/// naming the file when the shape does not fit the requested layout or cannot be told,
/// Error(invalid_argument) when six files are given with a layout other than faces.
/// Warnings (e.g. a lat-long that is not 2:1) are appended to `warnings`.
ChosenLayout choose_layout(const std::string& path, const LayoutRequest& request,
                           const io::ImageHeader& h, std::vector<std::string>& warnings);

/// The face-file names of a faces pattern: "{face}" replaced by px, nx, py, ny, pz, nz
/// (file order +X, -X, +Y, -Y, +Z, -Z). Empty if `pattern` holds no "{face}".
std::vector<std::string> expand_face_pattern(const std::string& pattern);

}  // namespace shbake::bake
