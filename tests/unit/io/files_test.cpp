// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "io/files.h"
#include "support/maps.h"
#include "support/temp_dir.h"

using shbake::io::write_file_atomically;

TEST_CASE("atomic writes create and replace files without leaving temporaries", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string path = dir.file("out.json");
  write_file_atomically(path, "first");
  CHECK(shbake::test::read_bytes(path) == "first");
  write_file_atomically(path, "second, longer");
  CHECK(shbake::test::read_bytes(path) == "second, longer");
  CHECK(dir.entries() == std::vector<std::string>{"out.json"});
}

TEST_CASE("atomic writes to an unwritable place fail cleanly", "[io][files]") {
  shbake::test::TempDir dir;
  CHECK_THROWS_WITH(write_file_atomically(dir.file("missing/out.json"), "x"),
                    Catch::Contains("missing/out.json") && Catch::Contains("temporary file"));
  CHECK_THROWS_WITH(write_file_atomically(dir.path().string(), "x"), Catch::Contains("is a directory"));
  if (::geteuid() != 0) {  // root ignores directory permissions
    const std::string locked = dir.file("locked");
    std::filesystem::create_directory(locked);
    ::chmod(locked.c_str(), 0500);
    CHECK_THROWS(write_file_atomically(locked + "/out.json", "x"));
  }
  const auto left = dir.entries();
  CHECK((left.empty() || left == std::vector<std::string>{"locked"}));
}

TEST_CASE("read_text_file reports missing files and directories as I/O errors", "[io][files]") {
  shbake::test::TempDir dir;
  auto is_io = [](const shbake::Error& e) { return e.kind() == shbake::ErrorKind::io; };
  CHECK_THROWS_MATCHES(shbake::io::read_text_file(dir.file("nope")), shbake::Error,
                       Catch::Predicate<shbake::Error>(is_io));
  CHECK_THROWS_MATCHES(shbake::io::read_text_file(dir.path().string()), shbake::Error,
                       Catch::Predicate<shbake::Error>(is_io));
}
