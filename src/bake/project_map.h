// SPDX-License-Identifier: MIT
// From an image file on disk to SH coefficients: open, choose the layout, read strips,
// apply the texel policy and the colour conversion (io/color.h), project. The one place that strings the stages together, used by
// every command that reads an environment map.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/rotation.h"
#include "envmap/project.h"
#include "envmap/texel_policy.h"
#include "io/coeff_json.h"
#include "io/color.h"
#include "io/image_reader.h"

namespace shbake::bake {

enum class LayoutChoice { automatic, latlong };

struct MapInput {
  std::string path;
  LayoutChoice layout = LayoutChoice::automatic;
  io::ReadOptions read;
  envmap::TexelPolicy texels;
  io::ColorOptions color;
};

struct ProjectedMap {
  io::CoeffDocument document;   ///< coefficients with every record filled in
  envmap::TexelReport texels;
  std::vector<std::string> warnings;  ///< for the user, printed by the CLI on stderr
};

/// Projects the map at `input.path`. Throws shbake::Error for every failure, with a message
/// naming the file and the stage (see io::ImageReader for the I/O cases); non-finite
/// texels under NonFinitePolicy::error give Error(invalid_input) with their count and the
/// first pixel. Colour errors are those of io::ColorContext: an unknown
/// --input-colorspace or --working-colorspace is Error(invalid_argument), raised before the
/// image is opened.
///
/// `rotations` are applied to the texel directions after options.axes and
/// options.rotation, in order, and recorded in the document's frame and `rotations`
/// (as is a non-identity options.rotation, as a matrix: step).
ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& options,
                         std::span<const RotationSpec> rotations = {});

}  // namespace shbake::bake
