// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <thread>

#include <pthread.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/cancel.h"
#include "core/error.h"
#include "io/files.h"
#include "support/maps.h"
#include "support/temp_dir.h"

namespace t_unit_io_files_test {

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

namespace {

// A character device to test with: /dev/null, unless a sandbox made it a regular file.
std::string char_device() {
  for (const char* path : {"/dev/null", "/dev/zero", "/dev/full"}) {
    struct stat st {};
    if (::stat(path, &st) == 0 && S_ISCHR(st.st_mode)) return path;
  }
  return {};
}

}  // namespace

TEST_CASE("inputs must be regular files: FIFOs, directories and devices are refused unopened",
          "[io][files]") {
  shbake::test::TempDir dir;
  using shbake::io::check_input_file;
  using shbake::io::input_file_problem;
  const std::string plain = dir.file("plain.txt"), fifo = dir.file("pipe"), link = dir.file("link");
  shbake::test::write_bytes(plain, "{}");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  std::filesystem::create_symlink(plain, link);
  CHECK(input_file_problem(plain).empty());
  CHECK(input_file_problem(link).empty());  // links are followed
  CHECK(input_file_problem(fifo) == "is a FIFO (named pipe), expected a regular file");
  CHECK(input_file_problem(dir.path().string()) == "is a directory, expected a regular file");
  if (const std::string device = char_device(); !device.empty()) {
    CHECK(input_file_problem(device) == "is a character device, expected a regular file");
  } else {
    WARN("SKIPPED: no character device among /dev/null, /dev/zero, /dev/full");
  }
  CHECK(input_file_problem(dir.file("missing")) == "no such file");
  auto is_io = [](const shbake::Error& e) { return e.kind() == shbake::ErrorKind::io; };
  CHECK_THROWS_MATCHES(check_input_file(fifo), shbake::Error, Catch::Predicate<shbake::Error>(is_io));
  // Every reader of whole files checks first: none of these may block on the FIFO (a
  // regression here hangs the test rather than failing it; ctest's timeout ends it).
  CHECK_THROWS_WITH(shbake::io::read_text_file(fifo), Catch::Contains("pipe: cannot open input: is a FIFO"));
  CHECK_THROWS_WITH(shbake::io::sha256_file(fifo), Catch::Contains("is a FIFO"));
  CHECK_THROWS_WITH(shbake::io::file_looks_like_json(fifo), Catch::Contains("is a FIFO"));
}

TEST_CASE("the temporary-file registry knows every temporary file and removes them on demand",
          "[io][files]") {
  shbake::test::TempDir dir;
  shbake::io::TempRegistry temps;
  const std::string out = dir.file("out.json");
  // A group written with the registry: while files are pending they are registered; once
  // renamed into place, forgotten.
  shbake::io::WriteOptions options;
  options.temps = &temps;
  {
    shbake::io::PendingFile pending(out, options);
    REQUIRE(temps.paths() == std::vector<std::string>{pending.temp_path()});
    CHECK(std::filesystem::exists(pending.temp_path()));
    pending.commit();
    CHECK(temps.paths().empty());
  }
  {
    shbake::io::PendingFile abandoned(dir.file("other.json"), options);
    CHECK(temps.paths().size() == 1);
  }
  CHECK(temps.paths().empty());  // destroyed uncommitted: removed and forgotten
  CHECK(dir.entries() == std::vector<std::string>{"out.json"});

  // remove_all (what a second SIGINT does) unlinks what is pending and refuses new ones.
  shbake::io::PendingFile left(dir.file("left.json"), options);
  const std::string temp = left.temp_path();
  temps.remove_all();
  CHECK_FALSE(std::filesystem::exists(temp));
  CHECK(temps.paths().empty());
  CHECK_THROWS_WITH(left.commit(), Catch::Contains("left.json: "));
  CHECK_THROWS_WITH(shbake::io::write_file_atomically(dir.file("new.json"), "x", options),
                    Catch::Contains("new.json: creating a temporary file"));
  CHECK(dir.entries() == std::vector<std::string>{"out.json"});
}

TEST_CASE("a cancelled write leaves the target as it was and no temporary file", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string path = dir.file("out.json"), other = dir.file("side.bin");
  shbake::test::write_bytes(path, "old");
  std::atomic<int> signal{0};
  shbake::io::TempRegistry temps;
  shbake::io::WriteOptions options;
  options.temps = &temps;
  options.cancel = shbake::CancelToken(signal);
  signal = SIGINT;
  CHECK_THROWS_AS(write_file_atomically(path, "new", options), shbake::Cancelled);
  const std::vector<shbake::io::OutputFile> group{{path, "new"}, {other, "new sidecar"}};
  CHECK_THROWS_AS(write_files_atomically(group, options), shbake::Cancelled);
  CHECK(shbake::test::read_bytes(path) == "old");
  CHECK(dir.entries() == std::vector<std::string>{"out.json"});
  CHECK(temps.paths().empty());
  signal = 0;
  write_files_atomically(group, options);
  CHECK(shbake::test::read_bytes(other) == "new sidecar");
}

TEST_CASE("an output that is a FIFO or a character device is written in place, not replaced",
          "[io][files]") {
  shbake::test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  std::string received;
  std::thread reader([&] { received = shbake::test::read_bytes(fifo); });
  write_file_atomically(fifo, "through the pipe");
  reader.join();
  CHECK(received == "through the pipe");
  struct stat st {};
  REQUIRE(::stat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  CHECK(dir.entries() == std::vector<std::string>{"pipe"});

  // A device: written to, or failing to be (/dev/full), but never replaced by a file, which
  // renaming a temporary over it as root would do.
  if (const std::string device = char_device(); !device.empty()) {
    try {
      write_file_atomically(device, "discarded");
    } catch (const shbake::Error& e) {
      CHECK(e.kind() == shbake::ErrorKind::io);
    }
    REQUIRE(::stat(device.c_str(), &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
  }
  CHECK_THROWS_WITH(write_file_atomically(dir.path().string(), "x"), Catch::Contains("is a directory"));
}

namespace {

// Runs `write` with SIGPIPE blocked in this thread, as shbake's signal watcher has it
// (cli/signals.h), so that a write to a pipe without a reader fails with EPIPE instead of
// ending the test process; the SIGPIPE then pending for this thread is taken back.
void with_sigpipe_blocked(const std::function<void()>& write) {
  sigset_t pipe_only, old;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  REQUIRE(::pthread_sigmask(SIG_BLOCK, &pipe_only, &old) == 0);
  write();
  const timespec none{0, 0};
  while (::sigtimedwait(&pipe_only, nullptr, &none) == SIGPIPE) {
  }
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

}  // namespace

TEST_CASE("a reader that closes its end of a FIFO stops the write as SIGPIPE would", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  // `| head -c 10`: the reader takes 10 bytes of 4 MiB and goes.
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    char head[10];
    std::size_t got = 0;
    while (fd >= 0 && got < sizeof head) {
      const ssize_t n = ::read(fd, head + got, sizeof head - got);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (fd >= 0) ::close(fd);
  });
  const std::string bytes(std::size_t{4} << 20, 'x');
  with_sigpipe_blocked([&] {
    try {
      write_file_atomically(fifo, bytes);
      FAIL("the write did not notice the reader going away");
    } catch (const shbake::Cancelled& e) {
      CHECK(e.signal() == SIGPIPE);
      CHECK(std::string(e.what()) == fifo + ": writing: the reader closed the pipe (SIGPIPE)");
    }
  });
  reader.join();
  CHECK(dir.entries() == std::vector<std::string>{"pipe"});
}

TEST_CASE("a write waiting for a reader that takes nothing sees a stop request within 0.1 s",
          "[io][files]") {
  // The reader opens the FIFO and reads nothing: the writer fills the pipe (64 KiB) and
  // then waits in poll(2), 0.1 s at a time, checking the token between the waits. The stop
  // request comes 0.2 s in; the write must end before the reader gives up (5 s, after which
  // a write blocked in write(2) would fail with EPIPE instead).
  constexpr double kReaderPatience = 5.0;
  constexpr double kStopAfter = 0.2;
  constexpr double kAllowed = 1.0;  // the CLI's promise; the wait slices are 0.1 s
  shbake::test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  std::atomic<int> signal{0};
  std::atomic<bool> done{false};
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kReaderPatience);
    while (!done && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (fd >= 0) ::close(fd);
  });
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::duration<double>(kStopAfter));
    signal = SIGTERM;
  });
  shbake::io::WriteOptions options;
  options.cancel = shbake::CancelToken(signal);
  const std::string bytes(std::size_t{1} << 20, 'x');
  const auto start = std::chrono::steady_clock::now();
  with_sigpipe_blocked([&] {
    CHECK_THROWS_AS(write_file_atomically(fifo, bytes, options), shbake::Cancelled);
  });
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  done = true;
  stopper.join();
  reader.join();
  CHECK(took < kStopAfter + kAllowed);
}

TEST_CASE("sha256_file stops at the next MiB once its token is set", "[io][files]") {
  shbake::test::TempDir dir;
  shbake::test::write_bytes(dir.file("data"), std::string(std::size_t{3} << 20, 'x'));
  std::atomic<int> signal{SIGINT};
  CHECK_THROWS_AS(shbake::io::sha256_file(dir.file("data"), shbake::CancelToken(signal)), shbake::Cancelled);
  signal = 0;
  CHECK(shbake::io::sha256_file(dir.file("data"), shbake::CancelToken(signal)).size() == 64);
}

TEST_CASE("read_text_file reads a file whole in 4 MiB steps, and stops at the next once asked", "[io][files][cancel]") {
  // Sizes at and around the step (a file that ends exactly at a step's end is the edge of
  // the loop), and an empty one; a JSON input of lmax 2800 is 580 MB, seconds of reading.
  shbake::test::TempDir dir;
  std::mt19937 rng(5);
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{8} << 20, (std::size_t{9} << 20) + 7}) {
    INFO("size " << size);
    std::string bytes(size, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    const std::string path = dir.file("f" + std::to_string(size));
    shbake::test::write_bytes(path, bytes);
    std::atomic<int> signal{0};
    CHECK(shbake::io::read_text_file(path, shbake::CancelToken(signal)) == bytes);
    signal = SIGTERM;
    CHECK_THROWS_AS(shbake::io::read_text_file(path, shbake::CancelToken(signal)), shbake::Cancelled);
  }
}

TEST_CASE("temporary files are named .NAME.tmp-XXXXXX.part, fit any file name and are never inputs",
          "[io][files]") {
  shbake::test::TempDir dir;
  using shbake::io::is_temporary_name;
  shbake::io::WriteOptions options;
  {
    const shbake::io::PendingFile pending(dir.file("out.json"), options);
    const std::string name = std::filesystem::path(pending.temp_path()).filename().string();
    INFO(name);
    REQUIRE(name.size() == std::string(".out.json.tmp-XXXXXX.part").size());
    CHECK(name.rfind(".out.json.tmp-", 0) == 0);
    CHECK(name.substr(name.size() - 5) == ".part");
    CHECK(is_temporary_name(name));
  }
  // The longest name a file system takes (255 bytes): its temporary is shortened to fit.
  const std::string longest(255 - 5, 'n');
  write_file_atomically(dir.file(longest + ".json"), "x");
  CHECK(shbake::test::read_bytes(dir.file(longest + ".json")) == "x");
  CHECK(dir.entries() == std::vector<std::string>{longest + ".json"});

  CHECK(is_temporary_name(".a.json.tmp-0aZ9xY.part"));
  CHECK(is_temporary_name(".a.json.tmp-0aZ9xY"));  // as earlier versions named them
  for (const char* other : {"a.json", ".a.json", "a.json.tmp-0aZ9xY.part", ".a.json.tmp-0aZ9x.part",
                            ".a.json.tmp-0a_9xY.part", ".a.json.tmp-0aZ9xY.json"}) {
    INFO(other);
    CHECK_FALSE(is_temporary_name(other));
  }
  // A stale temporary next to an output is never read as an input.
  const std::string stale = dir.file(".c.json.tmp-AbC123.part");
  shbake::test::write_bytes(stale, "{\"format\": \"shbake.sh-coefficients\"");
  CHECK_THAT(shbake::io::input_file_problem(stale), Catch::StartsWith("is the temporary file of an unfinished write"));
  CHECK_THROWS_WITH(shbake::io::read_text_file(stale), Catch::Contains("cannot open input: is the temporary file"));
}

TEST_CASE("a FIFO output with no reader fails after a short wait, or at once when cancelled", "[io][files]") {
  shbake::test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  CHECK_THROWS_WITH(write_file_atomically(fifo, "x"), Catch::Contains("pipe: cannot write output: is a FIFO "
                                                                      "(named pipe) with no reader"));
  // It waited for a reader, and not much longer (a loaded machine gets a generous margin).
  CHECK(seconds() >= shbake::io::kFifoReaderWaitSeconds);
  CHECK(seconds() < shbake::io::kFifoReaderWaitSeconds + 5.0);

  std::atomic<int> signal{0};
  shbake::io::WriteOptions options;
  options.cancel = shbake::CancelToken(signal);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    signal = SIGTERM;
  });
  const auto cancelled_at = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(write_file_atomically(fifo, "x", options), shbake::Cancelled);
  stopper.join();
  // Stopped within the poll interval of the signal, far sooner than the wait.
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - cancelled_at).count() <
        shbake::io::kFifoReaderWaitSeconds);
  CHECK(dir.entries() == std::vector<std::string>{"pipe"});
}

}  // namespace t_unit_io_files_test
