// SPDX-License-Identifier: MIT
// A fresh temporary folder per test, removed with everything in it when the test ends.
#pragma once

#include <filesystem>
#include <map>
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

/// Every regular file below `dir` (recursively) with its bytes, by path relative to `dir`:
/// to check that a failed or repeated run left files exactly as they were.
std::map<std::string, std::string> snapshot(const std::filesystem::path& dir);

}  // namespace shbake::test
