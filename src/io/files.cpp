// SPDX-License-Identifier: MIT
// The output half of io/files.h: a temporary file in the target folder renamed into place,
// devices and FIFOs written in place, a group of outputs all or nothing.
#include "io/files.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <climits>
#include <csignal>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "io/file_common.h"

namespace shbake::io {
namespace {

namespace fs = std::filesystem;
using file_common::file_type_name;
using file_common::kFileChunk;

[[noreturn]] void throw_errno(const std::string& path, const std::string& step, int err) {
  throw Error(ErrorKind::io, path + ": " + step + ": " + std::strerror(err));
}

constexpr std::string_view kTempMarker = ".tmp-";
constexpr std::string_view kTempRandom = "XXXXXX";
constexpr std::string_view kTempSuffix = ".part";
// The longest file name most file systems take (NAME_MAX).
constexpr std::size_t kMaxFileName = 255;

// The first `limit` bytes of `name`, not ending inside a UTF-8 sequence.
std::string utf8_prefix(const std::string& name, std::size_t limit) {
  if (name.size() <= limit) return name;
  std::size_t n = limit;
  while (n > 0 && (static_cast<unsigned char>(name[n]) & 0xC0) == 0x80) --n;
  return name.substr(0, n);
}

// mkstemps in the folder of `target`, ".NAME.tmp-XXXXXX.part" (files.h), registered with
// `temps` when there is one.
std::string make_temp_file(const std::string& target, TempRegistry* temps, int& fd) {
  const fs::path t(target);
  const fs::path dir = t.has_parent_path() ? t.parent_path() : fs::path(".");
  const std::size_t fixed = 1 + kTempMarker.size() + kTempRandom.size() + kTempSuffix.size();
  const std::string name = "." + utf8_prefix(t.filename().string(), kMaxFileName - fixed) +
                           std::string(kTempMarker) + std::string(kTempRandom) +
                           std::string(kTempSuffix);
  const std::string pattern = (dir / name).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int suffix = static_cast<int>(kTempSuffix.size());
  fd = temps != nullptr ? temps->make_temp(buf, suffix) : ::mkstemps(buf.data(), suffix);
  if (fd < 0) throw_errno(target, "creating a temporary file in " + dir.string(), errno);
  return buf.data();
}

void discard_temp(const std::string& temp, TempRegistry* temps) noexcept {
  if (temps != nullptr) {
    temps->discard(temp);
  } else {
    ::unlink(temp.c_str());
  }
}

void rename_temp(const std::string& temp, const std::string& target, TempRegistry* temps) {
  const int rc = temps != nullptr ? temps->rename_into_place(temp, target)
                                  : std::rename(temp.c_str(), target.c_str());
  if (rc != 0) throw_errno(target, "renaming the temporary file into place", errno);
}

// Closes a file descriptor and removes the temporary file unless released.
class TempFile {
 public:
  TempFile(std::string path, int fd, TempRegistry* temps)
      : path_(std::move(path)), fd_(fd), temps_(temps) {}
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) discard_temp(path_, temps_);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  int fd() const noexcept { return fd_; }
  const std::string& path() const noexcept { return path_; }
  int close() noexcept {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void release() noexcept { path_.clear(); }

 private:
  std::string path_;
  int fd_;
  TempRegistry* temps_;
};

// How long a write waits in poll(2) for a pipe, FIFO, socket or terminal to take more
// before it checks the cancel token again.
constexpr int kStreamWaitMs = 100;

[[noreturn]] void throw_broken_pipe(const std::string& path) {
  throw Cancelled(SIGPIPE, path + ": writing: the reader closed the pipe (SIGPIPE)");
}

enum class Sink {
  file,    ///< a regular file: written back to disk behind the writer
  device,  ///< /dev/null and the like: takes what it is given
  paced,   ///< a pipe, FIFO, socket or terminal: its reader decides the pace
};

Sink sink_of(int fd) noexcept {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Sink::device;
  if (S_ISREG(st.st_mode)) return Sink::file;
  if (S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode) || ::isatty(fd) == 1) return Sink::paced;
  return Sink::device;
}

// Starts the write-back of the chunk at [at, at + size) and waits for the one before it
// (at - size): the file never holds more than two chunks not yet on disk, so the fsync
// that ends an atomic write (which no signal interrupts) has that much left to do, not
// hundreds of megabytes. A hint: errors are left to fsync to report.
void write_behind(int fd, std::size_t at, std::size_t size) noexcept {
  const auto off = static_cast<off64_t>(at), len = static_cast<off64_t>(size);
  ::sync_file_range(fd, off, len, SYNC_FILE_RANGE_WRITE);
  if (at >= size) {
    ::sync_file_range(fd, off - len, len,
                      SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE | SYNC_FILE_RANGE_WAIT_AFTER);
  }
}

// Writes all of `bytes`, checking `cancel` before each chunk. Where the reader decides the
// pace (Sink::paced), the writer waits in poll(2) slices of kStreamWaitMs and writes at
// most PIPE_BUF bytes at a time, which a writable pipe takes without blocking, so a stop
// request is seen even while the reader takes nothing. EPIPE, the reader gone, is a stop
// by SIGPIPE (cli/signals.h), not an I/O error.
void write_all(int fd, std::string_view bytes, const std::string& path, const CancelToken& cancel) {
  const Sink sink = sink_of(fd);
  const bool paced = sink == Sink::paced;
  const std::size_t chunk = paced ? std::size_t{PIPE_BUF} : kFileChunk;
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  bool wait = paced;
  while (left > 0) {
    cancel.check();
    if (wait) {
      pollfd out{fd, POLLOUT, 0};
      const int ready = ::poll(&out, 1, kStreamWaitMs);
      if (ready < 0 && errno != EINTR) throw_errno(path, "waiting to write", errno);
      if (ready <= 0) continue;  // nothing taken yet: check again
    }
    const ssize_t n = ::write(fd, p, std::min(left, chunk));
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {  // a non-blocking descriptor: wait
        wait = true;
        continue;
      }
      if (errno == EPIPE) throw_broken_pipe(path);
      throw_errno(path, "writing", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    if (sink == Sink::file && static_cast<std::size_t>(n) == chunk) {
      write_behind(fd, static_cast<std::size_t>(p - bytes.data()) - chunk, chunk);
    }
  }
}

enum class TargetKind {
  file,    ///< a regular file or nothing yet: written atomically
  stream,  ///< an existing character device or FIFO (/dev/null, >(...)): written in place
};

// What an output path is. Renaming a temporary file over /dev/null (which root may do)
// would replace the device with a regular file, so devices and FIFOs are written in place,
// as a shell redirection does; directories, sockets and block devices are refused.
TargetKind target_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return TargetKind::file;
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return TargetKind::stream;
  const std::string why = S_ISDIR(st.st_mode) ? "" : ", expected a regular file, a character device or a FIFO";
  throw Error(ErrorKind::io, path + ": cannot write output: is " + file_type_name(st.st_mode) + why);
}

// An open descriptor, closed on destruction.
class Descriptor {
 public:
  explicit Descriptor(int fd = -1) noexcept : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(Descriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Descriptor& operator=(Descriptor&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

// Opens an existing device or FIFO for writing, without blocking: a FIFO that no process
// has open for reading fails with ENXIO, retried for kFifoReaderWaitSeconds (cancel
// checked), then refused.
Descriptor open_stream(const std::string& path, const CancelToken& cancel) {
  constexpr auto kPoll = std::chrono::milliseconds(10);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(kFifoReaderWaitSeconds));
  for (;;) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    if (fd >= 0) return Descriptor(fd);
    if (errno == EINTR) continue;
    struct stat st {};
    if (errno != ENXIO || ::stat(path.c_str(), &st) != 0 || !S_ISFIFO(st.st_mode)) {
      throw_errno(path, "opening the output", errno);
    }
    cancel.check();
    if (std::chrono::steady_clock::now() >= deadline) {
      char waited[32];
      std::snprintf(waited, sizeof waited, "%g", kFifoReaderWaitSeconds);
      throw Error(ErrorKind::io, path + ": cannot write output: is a FIFO (named pipe) with no reader (waited " +
                                     waited + " s); start the reader first, e.g. 'consumer < " + path + " &'");
    }
    std::this_thread::sleep_for(kPoll);
  }
}

// Writes all of `bytes` to a stream opened by open_stream (write_all: paced, checking
// `cancel` as it waits for a slow reader), then closes it.
void write_stream(Descriptor fd, const std::string& path, std::string_view bytes, const CancelToken& cancel) {
  write_all(fd.get(), bytes, path, cancel);
  if (::close(fd.release()) != 0) throw_errno(path, "closing", errno);
}

}  // namespace

bool is_temporary_name(std::string_view name) {
  if (name.size() < 2 || name.front() != '.') return false;
  if (name.ends_with(kTempSuffix)) name.remove_suffix(kTempSuffix.size());
  const std::size_t tail = kTempMarker.size() + kTempRandom.size();
  if (name.size() < 1 + tail) return false;
  const std::string_view end = name.substr(name.size() - tail);
  return end.starts_with(kTempMarker) &&
         std::all_of(end.begin() + static_cast<std::ptrdiff_t>(kTempMarker.size()), end.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; });
}

int TempRegistry::make_temp(std::vector<char>& name, int suffix_length) {
  const std::lock_guard lock(mutex_);
  if (closed_) {
    errno = ECANCELED;
    return -1;
  }
  // Room first, so that nothing can throw between creating the file and registering it.
  temps_.emplace_back(name.size(), '\0');
  const int fd = ::mkstemps(name.data(), suffix_length);
  if (fd < 0) {
    const int err = errno;
    temps_.pop_back();
    errno = err;
    return -1;
  }
  temps_.back().assign(name.data());  // no longer than the reserved size: no allocation
  return fd;
}

int TempRegistry::rename_into_place(const std::string& temp, const std::string& target) {
  const std::lock_guard lock(mutex_);
  if (closed_) {
    errno = ECANCELED;
    return -1;
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) return -1;
  temps_.erase(std::remove(temps_.begin(), temps_.end(), temp), temps_.end());
  return 0;
}

void TempRegistry::discard(const std::string& temp) noexcept {
  const std::lock_guard lock(mutex_);
  ::unlink(temp.c_str());
  temps_.erase(std::remove(temps_.begin(), temps_.end(), temp), temps_.end());
}

void TempRegistry::remove_all() noexcept {
  const std::lock_guard lock(mutex_);
  closed_ = true;
  for (const std::string& t : temps_) ::unlink(t.c_str());
  temps_.clear();
}

std::vector<std::string> TempRegistry::paths() const {
  const std::lock_guard lock(mutex_);
  return temps_;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  write_file_atomically(path, bytes, WriteOptions{});
}

PendingFile::PendingFile(std::string path, const WriteOptions& options)
    : path_(std::move(path)), temps_(options.temps) {
  options.cancel.check();
  if (target_kind(path_) != TargetKind::file) {
    throw Error(ErrorKind::io, path_ + ": cannot write output through a temporary file: not a regular file");
  }
  int fd = -1;
  temp_ = make_temp_file(path_, temps_, fd);
  ::close(fd);
}

PendingFile::~PendingFile() {
  if (!temp_.empty()) discard_temp(temp_, temps_);
}

void PendingFile::commit() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::chmod(temp_.c_str(), 0666 & ~mask) != 0) throw_errno(path_, "setting permissions", errno);
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0) throw_errno(path_, "reopening the temporary file", errno);
  const int synced = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (synced != 0) throw_errno(path_, "flushing", err);
  rename_temp(temp_, path_, temps_);
  temp_.clear();
}

namespace {

// True if `path` is a regular file holding exactly `bytes`. Any doubt (missing, another
// size, unreadable) answers false, which makes the caller write the file. Checks `cancel`
// per MiB compared (an unchanged output of hundreds of MB is a second of reading).
bool file_holds(const std::string& path, std::string_view bytes, const CancelToken& cancel) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) != bytes.size() || ec) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<char> buf(std::min<std::size_t>(bytes.size(), std::size_t{1} << 20));
  std::size_t at = 0;
  while (at < bytes.size()) {
    cancel.check();
    const std::size_t want = std::min(buf.size(), bytes.size() - at);
    in.read(buf.data(), static_cast<std::streamsize>(want));
    if (static_cast<std::size_t>(in.gcount()) != want) return false;
    if (std::memcmp(buf.data(), bytes.data() + at, want) != 0) return false;
    at += want;
  }
  return in.peek() == std::char_traits<char>::eof();
}

}  // namespace

WriteOutcome write_file_atomically(const std::string& path, std::string_view bytes,
                                   const WriteOptions& options) {
  options.cancel.check();
  if (path == "-") {
    // Whatever stdio holds goes first; then the bytes straight to the descriptor.
    if (std::fflush(stdout) != 0) {
      if (errno == EPIPE) throw_broken_pipe("<stdout>");
      throw_errno("<stdout>", "writing", errno);
    }
    write_all(STDOUT_FILENO, bytes, "<stdout>", options.cancel);
    return WriteOutcome::written;
  }
  if (options.keep_identical && file_holds(path, bytes, options.cancel)) return WriteOutcome::unchanged;
  if (target_kind(path) == TargetKind::stream) {
    write_stream(open_stream(path, options.cancel), path, bytes, options.cancel);
    return WriteOutcome::written;
  }
  int fd = -1;
  std::string name = make_temp_file(path, options.temps, fd);
  TempFile temp(std::move(name), fd, options.temps);
  write_all(temp.fd(), bytes, path, options.cancel);
  // mkstemp creates the file 0600; give it the mode a plain creat() would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(temp.fd(), 0666 & ~mask) != 0) throw_errno(path, "setting permissions", errno);
  if (::fsync(temp.fd()) != 0) throw_errno(path, "flushing", errno);
  if (temp.close() != 0) throw_errno(path, "closing", errno);
  options.cancel.check();
  rename_temp(temp.path(), path, options.temps);
  temp.release();
  return WriteOutcome::written;
}

std::vector<WriteOutcome> write_files_atomically(std::span<const OutputFile> files,
                                                 const WriteOptions& options) {
  std::vector<WriteOutcome> outcomes(files.size(), WriteOutcome::unchanged);
  std::vector<std::unique_ptr<PendingFile>> pending(files.size());
  // Devices and FIFOs, opened with the temporary files (a FIFO with no reader fails the
  // group before anything is renamed), written in place at the end.
  std::vector<Descriptor> stream(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    const OutputFile& f = files[i];
    if (f.path == "-") {
      throw Error(ErrorKind::invalid_argument,
                  "<stdout>: a group of outputs cannot be written to standard output");
    }
    if (options.keep_identical && file_holds(f.path, f.bytes, options.cancel)) continue;
    if (target_kind(f.path) == TargetKind::stream) {
      stream[i] = open_stream(f.path, options.cancel);
      continue;
    }
    pending[i] = std::make_unique<PendingFile>(f.path, options);
    const int fd = ::open(pending[i]->temp_path().c_str(), O_WRONLY | O_TRUNC);
    if (fd < 0) throw_errno(f.path, "opening the temporary file", errno);
    try {
      write_all(fd, f.bytes, f.path, options.cancel);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) throw_errno(f.path, "closing", errno);
  }
  // All or nothing: a cancellation stops the group before the first rename, never between.
  options.cancel.check();
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!pending[i]) continue;
    pending[i]->commit();
    outcomes[i] = WriteOutcome::written;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (stream[i].get() < 0) continue;
    write_stream(std::move(stream[i]), files[i].path, files[i].bytes, options.cancel);
    outcomes[i] = WriteOutcome::written;
  }
  return outcomes;
}

bool create_output_folder(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw Error(ErrorKind::io, dir + ": cannot write output: not a folder");
    return false;
  }
  if (!fs::create_directories(dir, ec) && ec) {
    throw Error(ErrorKind::io, dir + ": cannot write output: creating the folder: " + ec.message());
  }
  return true;
}

void remove_empty_folder(const std::string& dir) noexcept {
  std::error_code ec;
  if (fs::is_directory(dir, ec) && fs::is_empty(dir, ec)) fs::remove(dir, ec);
}

}  // namespace shbake::io
