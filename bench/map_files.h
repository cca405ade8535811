// SPDX-License-Identifier: MIT
// The real maps a benchmark reads: image files of folders of ../shared/hdri (or the
// repository's data/hdri, which has the same folder names).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bake/layout_choice.h"

namespace shbake::bench {

struct MapFile {
  std::string path;
  std::string name;  ///< group/file
  bake::LayoutChoice layout = bake::LayoutChoice::automatic;
};

/// The .exr and .hdr files of `groups` (folders of root), sorted by name within a group.
/// WavyLinesSphere.exr, a picture of a mirror ball, gets --layout mirrorball.
std::vector<MapFile> map_files(const std::filesystem::path& root, const std::vector<std::string>& groups);

}  // namespace shbake::bench
