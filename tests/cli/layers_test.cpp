// SPDX-License-Identifier: MIT
// The layers of src/ (docs/hacking.md, "Layers"; src/CMakeLists.txt builds each folder
// against an include root holding only the folders below it, so an upward include is "file
// not found"). This test is the second half of that fence: it refuses what the roots cannot
// see, a relative include ("../io/files.h") or one that names no folder, and it states the
// same table, so that a change to one without the other fails here. Third-party headers stay
// in their layer: OpenEXR, OpenColorIO, OpenImageIO and nlohmann-json in src/io, CLI11 in
// src/cli.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "support/maps.h"
#include "support/run.h"

namespace t_cli_layers_test {

namespace fs = std::filesystem;
namespace t = shbake::test;

namespace {

// Folder -> the folders its files may include (their own among them).
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> table{
      {"core", {"core"}},
      {"sh", {"core", "sh"}},
      {"envmap", {"core", "sh", "envmap"}},
      {"brdf", {"core", "sh", "envmap", "brdf"}},
      {"targets", {"core", "sh", "envmap", "targets"}},
      {"io", {"core", "sh", "envmap", "brdf", "targets", "io"}},
      {"bake", {"core", "sh", "envmap", "brdf", "targets", "io", "bake"}},
      {"cli", {"core", "sh", "envmap", "brdf", "targets", "io", "bake", "cli"}},
  };
  return table;
}

// The layer whose library alone may include a third-party header, by its include path.
std::string owner_of(const std::string& header) {
  static const std::regex io_headers(R"(^(OpenImageIO/|OpenColorIO/|OpenEXR/|Imath/|nlohmann/|Imf|Iex|half\.h))");
  if (std::regex_search(header, io_headers)) return "io";
  if (header.rfind("CLI/", 0) == 0) return "cli";
  return "";
}

struct Include {
  bool quoted = false;
  std::string path;
};

std::vector<Include> includes_of(const std::string& text) {
  static const std::regex line(R"((^|\n)[ \t]*#[ \t]*include[ \t]*(["<])([^">\n]*)[">])");
  std::vector<Include> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it) {
    out.push_back({(*it)[2] == "\"", (*it)[3]});
  }
  return out;
}

// Each source file of src/ with its folder (src/io/oiio/ is part of io).
std::vector<std::pair<std::string, fs::path>> sources() {
  std::vector<std::pair<std::string, fs::path>> out;
  const fs::path src = fs::path(t::source_dir()) / "src";
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".cpp" && ext != ".h" && ext != ".inc" && ext != ".in") continue;
    out.emplace_back(fs::relative(e.path(), src).begin()->string(), e.path());
  }
  return out;
}

// Why `inc`, included from a file of `folder`, breaks the layers; empty if it does not.
std::string violation(const std::string& folder, const Include& inc) {
  if (inc.quoted) {
    if (inc.path.find("..") != std::string::npos || inc.path.front() == '/') return "relative or absolute path";
    const auto slash = inc.path.find('/');
    if (slash == std::string::npos) return "names no folder";
    const auto& mine = allowed().at(folder);
    if (!mine.contains(inc.path.substr(0, slash))) return "a folder above " + folder;
    return "";
  }
  const std::string owner = owner_of(inc.path);
  if (!owner.empty() && owner != folder) return "a library of the " + owner + " layer only";
  return "";
}

}  // namespace

TEST_CASE("every include of src/ stays within its layer", "[cli][layers]") {
  int files = 0;
  int quoted = 0;
  for (const auto& [folder, path] : sources()) {
    INFO(path.string());
    REQUIRE(allowed().contains(folder));
    ++files;
    for (const Include& inc : includes_of(t::read_bytes(path.string()))) {
      INFO(inc.path);
      quoted += inc.quoted ? 1 : 0;
      CHECK(violation(folder, inc).empty());
    }
  }
  // The source tree is scanned, not an empty folder: over 200 files, 800 project includes.
  CHECK(files > 200);
  CHECK(quoted > 800);
}

TEST_CASE("the layer check refuses what the include roots cannot see", "[cli][layers]") {
  // The check itself, on the includes the acceptance of issue 21 names.
  CHECK(violation("sh", {true, "io/files.h"}) == "a folder above sh");
  CHECK(violation("sh", {true, "../io/files.h"}) == "relative or absolute path");
  CHECK(violation("targets", {true, "io/irradiance_json.h"}) == "a folder above targets");
  CHECK(violation("core", {true, "sh/coeffs.h"}) == "a folder above core");
  CHECK(violation("io", {true, "bake/verify.h"}) == "a folder above io");
  CHECK(violation("bake", {true, "cli/exit_codes.h"}) == "a folder above bake");
  CHECK(violation("envmap", {true, "coeffs.h"}) == "names no folder");
  CHECK(violation("bake", {false, "nlohmann/json.hpp"}) == "a library of the io layer only");
  CHECK(violation("sh", {false, "ImfHeader.h"}) == "a library of the io layer only");
  CHECK(violation("io", {false, "CLI/CLI.hpp"}) == "a library of the cli layer only");
  CHECK(violation("io", {false, "OpenImageIO/imageio.h"}).empty());
  CHECK(violation("cli", {true, "io/files.h"}).empty());
  CHECK(violation("sh", {false, "vector"}).empty());
}

}  // namespace t_cli_layers_test
