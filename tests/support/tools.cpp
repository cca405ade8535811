// SPDX-License-Identifier: MIT
#include "support/tools.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

namespace shbake::test {

std::optional<std::string> find_tool(const std::string& name, const std::string& package) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = (std::filesystem::path(dir) / name).string();
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) {
      return candidate;
    }
  }
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") {
    FAIL(name << " is not installed (Debian package " << package << "; required under CI=true)");
  }
  WARN("SKIPPED: " << name << " is not installed (Debian package " << package << ")");
  return std::nullopt;
}

}  // namespace shbake::test
