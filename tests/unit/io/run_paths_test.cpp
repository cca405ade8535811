// SPDX-License-Identifier: MIT
// io::RunPaths: which paths are one file (existing or not yet), and which clashes are refused.
#include <catch2/catch.hpp>

#include <filesystem>

#include "core/error.h"
#include "io/run_paths.h"
#include "support/maps.h"
#include "support/temp_dir.h"

namespace t_unit_io_run_paths_test {

namespace fs = std::filesystem;
using shbake::ErrorKind;
using shbake::io::file_identity;
using shbake::io::PathClaim;
using shbake::io::PathSource;
using shbake::io::PathUse;
using shbake::io::RunPaths;

TEST_CASE("file_identity: one file through links, one future file however it is spelt", "[io][run-paths]") {
  shbake::test::TempDir dir;
  const std::string d = dir.path().string();
  shbake::test::write_bytes(dir.file("a"), "x");
  shbake::test::write_bytes(dir.file("b"), "x");
  fs::create_symlink(dir.file("a"), dir.file("sym"));
  fs::create_hard_link(dir.file("a"), dir.file("hard"));
  fs::create_directory(dir.file("sub"));
  fs::create_directory_symlink(dir.file("sub"), dir.file("sub-link"));
  // Existing files: device and inode.
  CHECK(file_identity(dir.file("a")) == file_identity(dir.file("sym")));
  CHECK(file_identity(dir.file("a")) == file_identity(dir.file("hard")));
  CHECK(file_identity(dir.file("a")) == file_identity(d + "/sub/../a"));
  CHECK(file_identity(dir.file("a")) != file_identity(dir.file("b")));
  CHECK(file_identity(dir.file("a")).rest.empty());
  // Files not there yet: their folder's identity and the name.
  CHECK(file_identity(dir.file("new")) == file_identity(d + "//./new"));
  CHECK(file_identity(dir.file("sub/new")) == file_identity(dir.file("sub-link/new")));
  CHECK(file_identity(dir.file("new")) != file_identity(dir.file("sub/new")));
  CHECK(file_identity(dir.file("new")).rest == "new");
  // Below folders not there yet: the nearest existing folder and the rest, normalised.
  CHECK(file_identity(dir.file("x/y/new")) == file_identity(d + "/x/z/../y//new"));
  CHECK(file_identity(dir.file("x/y/new")) == file_identity(dir.file("sub-link/../x/y/new")));
  CHECK(file_identity(dir.file("x/y/new")).rest == "x/y/new");
  CHECK(file_identity(dir.file("x/y/new")) != file_identity(dir.file("x/new")));
}

namespace {

PathClaim out(const std::string& role, const std::string& path, PathSource source = PathSource::command_line) {
  return {role, path, PathUse::output, source};
}
PathClaim in(const std::string& path, const std::string& role = {}) { return {role, path, PathUse::input}; }

ErrorKind kind_of(RunPaths& paths, const std::vector<PathClaim>& claims) {
  try {
    paths.claim(claims);
  } catch (const shbake::Error& e) {
    return e.kind();
  }
  FAIL("no clash refused");
  return ErrorKind::internal;
}

}  // namespace

TEST_CASE("RunPaths refuses outputs on inputs or on each other, naming both roles", "[io][run-paths]") {
  shbake::test::TempDir dir;
  const std::string map = dir.file("map.exr"), o = dir.file("o.json");
  shbake::test::write_bytes(map, "pixels");
  {
    RunPaths paths;
    paths.claim(std::vector<PathClaim>{in(map), in(map, "a map of environment a"), out("-o", o)});
    CHECK_NOTHROW(paths.claim(out("-o", o)));  // the same claim again: nothing new
    CHECK_NOTHROW(paths.claim(out("", o)));    // an output written that was claimed before
    CHECK_THROWS_WITH(paths.claim(out("--depfile", o)),
                      "--depfile " + o + ": is the same file as -o " + o +
                          "; two outputs of one run cannot share a file (give one of them another name)");
    CHECK_FALSE(paths.shares_file("--report", dir.file("r.json")));
    CHECK(paths.shares_file("--report", o));
  }
  {
    RunPaths paths;
    paths.claim(out("the record of environment a", dir.file("map.exr"), PathSource::input_file));
    CHECK_THROWS_WITH(paths.claim(in(map, "a map of environment a")),
                      "the record of environment a " + map + ": is the same file as the input " + map +
                          " (a map of environment a); refusing to overwrite an input (give the output another name)");
  }
  // The kind: invalid input when an input file (a manifest) chose every output involved,
  // a usage error as soon as the command line named one.
  RunPaths a;
  CHECK(kind_of(a, {in(map), out("the output of x", map, PathSource::input_file)}) == ErrorKind::invalid_input);
  RunPaths b;
  CHECK(kind_of(b, {out("--report", o), out("the output of x", o, PathSource::input_file)}) ==
        ErrorKind::invalid_argument);
  RunPaths c;
  CHECK(kind_of(c, {out("the output of x", o, PathSource::input_file), out("the output of y", o,
                                                                          PathSource::input_file)}) ==
        ErrorKind::invalid_input);
  RunPaths d;
  CHECK(kind_of(d, {in(map), out("-o", map)}) == ErrorKind::invalid_argument);
  RunPaths e;
  CHECK(kind_of(e, {out("-o", dir.file(".o.json.tmp-AbC123.part"))}) == ErrorKind::invalid_argument);
  // Stdout and empty paths are no files.
  RunPaths f;
  CHECK_NOTHROW(f.claim(std::vector<PathClaim>{out("-o", "-"), out("--report", "-"), out("--depfile", "")}));
}

}  // namespace t_unit_io_run_paths_test
