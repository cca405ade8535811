// SPDX-License-Identifier: MIT
#include "io/files.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/sha256.h"

namespace shbake::io {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void throw_errno(const std::string& path, const std::string& step, int err) {
  throw Error(ErrorKind::io, path + ": " + step + ": " + std::strerror(err));
}

// Closes a file descriptor and unlinks the temporary file unless released.
class TempFile {
 public:
  TempFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) ::unlink(path_.c_str());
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
};

void write_all(int fd, std::string_view bytes, const std::string& path) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno(path, "writing", errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

std::string sha256_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::io, path + ": cannot open input for hashing");
  Sha256 hash;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    hash.update(std::as_bytes(std::span<const char>(buf.data(), got)));
  }
  if (in.bad()) throw Error(ErrorKind::io, path + ": read error while hashing");
  return hash.hex_digest();
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw Error(ErrorKind::io, path + ": cannot open input: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorKind::io, path + ": cannot open input: " + std::strerror(errno));
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(ErrorKind::io, path + ": read error");
  return text;
}

bool file_looks_like_json(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw Error(ErrorKind::io, path + ": cannot open input: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::io, path + ": cannot open input: " + std::strerror(errno));
  char c = 0;
  while (in.get(c)) {
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return c == '{';
  }
  return false;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  if (path == "-") {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() ||
        std::fflush(stdout) != 0) {
      throw_errno("<stdout>", "writing", errno);
    }
    return;
  }
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw Error(ErrorKind::io, path + ": cannot write output: is a directory");
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw_errno(path, "creating a temporary file in " + dir.string(), errno);
  TempFile temp(name.data(), fd);
  write_all(temp.fd(), bytes, path);
  // mkstemp creates the file 0600; give it the mode a plain creat() would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(temp.fd(), 0666 & ~mask) != 0) throw_errno(path, "setting permissions", errno);
  if (::fsync(temp.fd()) != 0) throw_errno(path, "flushing", errno);
  if (temp.close() != 0) throw_errno(path, "closing", errno);
  if (std::rename(temp.path().c_str(), path.c_str()) != 0) {
    throw_errno(path, "renaming the temporary file into place", errno);
  }
  temp.release();
}

PendingFile::PendingFile(std::string path) : path_(std::move(path)) {
  const fs::path target(path_);
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    throw Error(ErrorKind::io, path_ + ": cannot write output: is a directory");
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw_errno(path_, "creating a temporary file in " + dir.string(), errno);
  ::close(fd);
  temp_ = name.data();
}

PendingFile::~PendingFile() {
  if (!temp_.empty()) ::unlink(temp_.c_str());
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
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    throw_errno(path_, "renaming the temporary file into place", errno);
  }
  temp_.clear();
}

namespace {

// True if `path` is a regular file holding exactly `bytes`. Any doubt (missing, another
// size, unreadable) answers false, which makes the caller write the file.
bool file_holds(const std::string& path, std::string_view bytes) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) != bytes.size() || ec) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<char> buf(std::min<std::size_t>(bytes.size(), std::size_t{1} << 20));
  std::size_t at = 0;
  while (at < bytes.size()) {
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
  if (options.keep_identical && path != "-" && file_holds(path, bytes)) {
    return WriteOutcome::unchanged;
  }
  write_file_atomically(path, bytes);
  return WriteOutcome::written;
}

std::vector<WriteOutcome> write_files_atomically(std::span<const OutputFile> files,
                                                 const WriteOptions& options) {
  std::vector<WriteOutcome> outcomes(files.size(), WriteOutcome::unchanged);
  std::vector<std::unique_ptr<PendingFile>> pending(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    const OutputFile& f = files[i];
    if (f.path == "-") {
      throw Error(ErrorKind::invalid_argument,
                  "<stdout>: a group of outputs cannot be written to standard output");
    }
    if (options.keep_identical && file_holds(f.path, f.bytes)) continue;
    pending[i] = std::make_unique<PendingFile>(f.path);
    const int fd = ::open(pending[i]->temp_path().c_str(), O_WRONLY | O_TRUNC);
    if (fd < 0) throw_errno(f.path, "opening the temporary file", errno);
    try {
      write_all(fd, f.bytes, f.path);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) throw_errno(f.path, "closing", errno);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!pending[i]) continue;
    pending[i]->commit();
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
