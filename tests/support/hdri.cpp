// SPDX-License-Identifier: MIT
#include "support/hdri.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

namespace shbake::test {

std::optional<std::filesystem::path> hdri_dir() {
  const std::filesystem::path dir = SHBAKE_TEST_HDRI_DIR;
  if (std::filesystem::is_directory(dir)) return dir;
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") {
    FAIL("the real HDR maps folder " << dir.string() << " is missing (required under CI=true)");
  }
  WARN("SKIPPED: the real HDR maps folder " << dir.string() << " is missing");
  return std::nullopt;
}

}  // namespace shbake::test
