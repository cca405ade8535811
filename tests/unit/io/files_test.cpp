// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "io/files.h"
#include "support/maps.h"
#include "support/temp_dir.h"

using shbake::io::write_file_atomically;
using shbake::io::write_files_atomically;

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

namespace {

// An mtime far in the past, set by hand, so that "unchanged" needs no sleeping: any write
// moves the file's mtime to now.
constexpr std::int64_t kOldMtimeSeconds = 1'000'000'000;  // 2001-09-09

void set_old_mtime(const std::string& path) {
  const timespec times[2] = {{kOldMtimeSeconds, 0}, {kOldMtimeSeconds, 0}};
  REQUIRE(::utimensat(AT_FDCWD, path.c_str(), times, 0) == 0);
}

std::int64_t mtime_seconds(const std::string& path) {
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  return static_cast<std::int64_t>(st.st_mtim.tv_sec);
}

}  // namespace

TEST_CASE("keep_identical leaves a file with the same bytes untouched, mtime included",
          "[io][files]") {
  using shbake::io::WriteOptions;
  using shbake::io::WriteOutcome;
  shbake::test::TempDir dir;
  const std::string path = dir.file("out.json");
  const WriteOptions keep{.keep_identical = true};
  CHECK(write_file_atomically(path, "same bytes", keep) == WriteOutcome::written);  // new file
  set_old_mtime(path);
  CHECK(write_file_atomically(path, "same bytes", keep) == WriteOutcome::unchanged);
  CHECK(mtime_seconds(path) == kOldMtimeSeconds);
  CHECK(shbake::test::read_bytes(path) == "same bytes");

  // Same size, other bytes: rewritten.
  CHECK(write_file_atomically(path, "same BYTES", keep) == WriteOutcome::written);
  CHECK(mtime_seconds(path) != kOldMtimeSeconds);
  CHECK(shbake::test::read_bytes(path) == "same BYTES");

  // Other size: rewritten; a prefix of the old bytes is not "the same".
  set_old_mtime(path);
  CHECK(write_file_atomically(path, "same", keep) == WriteOutcome::written);
  CHECK(mtime_seconds(path) != kOldMtimeSeconds);

  // Without the option identical bytes are rewritten as before.
  set_old_mtime(path);
  CHECK(write_file_atomically(path, "same", WriteOptions{}) == WriteOutcome::written);
  CHECK(mtime_seconds(path) != kOldMtimeSeconds);

  // An empty file stays empty and untouched.
  const std::string empty = dir.file("empty");
  write_file_atomically(empty, "");
  set_old_mtime(empty);
  CHECK(write_file_atomically(empty, "", keep) == WriteOutcome::unchanged);
  CHECK(mtime_seconds(empty) == kOldMtimeSeconds);
  CHECK(dir.entries() == std::vector<std::string>{"empty", "out.json"});
}

TEST_CASE("keep_identical compares files larger than its read buffer", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string path = dir.file("big.bin");
  std::string bytes(3 * (std::size_t{1} << 20) + 17, '\0');  // 3 MiB + 17: several 1 MiB chunks
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 131) % 251);
  const shbake::io::WriteOptions keep{.keep_identical = true};
  write_file_atomically(path, bytes, keep);
  set_old_mtime(path);
  CHECK(write_file_atomically(path, bytes, keep) == shbake::io::WriteOutcome::unchanged);
  bytes[bytes.size() - 1] ^= 1;  // the last byte, in the last partial chunk
  CHECK(write_file_atomically(path, bytes, keep) == shbake::io::WriteOutcome::written);
  CHECK(shbake::test::read_bytes(path) == bytes);
}

TEST_CASE("a group of files is written together or not at all", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string a = dir.file("tex.exr"), b = dir.file("tex.json");
  using shbake::io::OutputFile;
  using shbake::io::WriteOutcome;
  const shbake::io::WriteOptions keep{.keep_identical = true};
  std::vector<OutputFile> files{{a, "pixels"}, {b, "sidecar"}};
  CHECK(write_files_atomically(files, keep) ==
        std::vector<WriteOutcome>{WriteOutcome::written, WriteOutcome::written});
  CHECK(shbake::test::read_bytes(a) == "pixels");
  CHECK(shbake::test::read_bytes(b) == "sidecar");
  // Only the file whose bytes change is rewritten.
  files[1].bytes = "sidecar 2";
  CHECK(write_files_atomically(files, keep) ==
        std::vector<WriteOutcome>{WriteOutcome::unchanged, WriteOutcome::written});
  CHECK(shbake::test::read_bytes(b) == "sidecar 2");
  // The second file cannot be created: the first, although written to its temporary file,
  // is not renamed into place, and no temporary is left.
  const std::vector<OutputFile> broken{{a, "new pixels"}, {dir.file("missing/tex.json"), "x"}};
  CHECK_THROWS_WITH(write_files_atomically(broken, keep), Catch::Contains("missing/tex.json"));
  CHECK(shbake::test::read_bytes(a) == "pixels");
  CHECK(dir.entries() == std::vector<std::string>{"tex.exr", "tex.json"});
  const std::vector<OutputFile> to_stdout{{"-", "x"}};
  CHECK_THROWS_WITH(write_files_atomically(to_stdout, keep), Catch::Contains("standard output"));
}
