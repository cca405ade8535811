// SPDX-License-Identifier: MIT
// A fresh temporary folder per test, removed with everything in it when the test ends.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace shbake::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Names of every entry in the folder (to check that no temporary file was left behind).
  std::vector<std::string> entries() const;

 private:
  std::filesystem::path path_;
};

}  // namespace shbake::test
