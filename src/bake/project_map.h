// SPDX-License-Identifier: MIT
// From an image file on disk to SH coefficients: open, choose the layout, read strips,
// apply the texel policy, project. The one place that strings the stages together, used by
// every command that reads an environment map.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "envmap/project.h"
#include "envmap/texel_policy.h"
#include "io/coeff_json.h"
#include "io/image_reader.h"

namespace shbake::bake {

enum class LayoutChoice { automatic, latlong };

struct MapInput {
  std::string path;
  LayoutChoice layout = LayoutChoice::automatic;
  io::ReadOptions read;
  envmap::TexelPolicy texels;
};

struct ProjectedMap {
  io::CoeffDocument document;   ///< coefficients with every record filled in
  envmap::TexelReport texels;
  std::vector<std::string> warnings;  ///< for the user, printed by the CLI on stderr
};

/// Sees every strip of float RGB rows [y0, y0 + rows) after the texel policy, in ascending
/// order on the calling thread, with the layout chosen for the file.
using StripObserver =
    std::function<void(const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb)>;

/// Projects the map at `input.path`. Throws shbake::Error for every failure, with a message
/// naming the file and the stage (see io::ImageReader for the I/O cases); non-finite
/// texels under NonFinitePolicy::error give Error(invalid_input) with their count and the
/// first pixel. `observer`, if set, sees each strip before it is projected.
ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& options,
                         const StripObserver& observer = {});

/// Reads the map at `input.path` strip by strip exactly as project_map does (same layout
/// choice and texel policy, same errors) and shows every strip to `observer`, without
/// projecting: the second streaming pass of stages that need the texels themselves.
void scan_map(const MapInput& input, const StripObserver& observer);

}  // namespace shbake::bake
