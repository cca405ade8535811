// SPDX-License-Identifier: MIT
#include "map_files.h"

#include <algorithm>

namespace shbake::bench {

std::vector<MapFile> map_files(const std::filesystem::path& root, const std::vector<std::string>& groups) {
  std::vector<MapFile> out;
  for (const std::string& g : groups) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(root / g)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".exr" || ext == ".hdr") names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) {
      MapFile m{(root / g / n).string(), g + "/" + n};
      if (n == "WavyLinesSphere.exr") m.layout = bake::LayoutChoice::mirrorball;
      out.push_back(m);
    }
  }
  return out;
}

}  // namespace shbake::bench
