// SPDX-License-Identifier: MIT
// The input half of io/files.h: what is wrong with an input file, and reading one whole
// (hashing it, reading its text, a look at its first byte), checking for cancellation.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/sha256.h"
#include "io/file_common.h"
#include "io/files.h"

namespace shbake::io {

namespace fs = std::filesystem;
using file_common::file_type_name;
using file_common::kFileChunk;

const char* file_common::file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

std::string input_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return errno == ENOENT ? std::string("no such file") : std::string(std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    const std::string type = file_type_name(st.st_mode);
    return (type.rfind("a ", 0) == 0 ? "is " + type : type) + ", expected a regular file";
  }
  if (::access(path.c_str(), R_OK) != 0) return "permission denied";
  if (is_temporary_name(fs::path(path).filename().string())) {
    return "is the temporary file of an unfinished write (of a run still writing, or left by one "
           "that was killed: it may be incomplete), not an output";
  }
  return {};
}

void check_input_file(const std::string& path) {
  const std::string problem = input_file_problem(path);
  if (!problem.empty()) throw Error(ErrorKind::io, path + ": cannot open input: " + problem);
}

std::string sha256_file(const std::string& path, const CancelToken& cancel) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::io, path + ": cannot open input for hashing");
  Sha256 hash;
  std::vector<char> buf(1 << 20);
  while (in) {
    cancel.check();
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    hash.update(std::as_bytes(std::span<const char>(buf.data(), got)));
  }
  if (in.bad()) throw Error(ErrorKind::io, path + ": read error while hashing");
  return hash.hex_digest();
}

std::string read_text_file(const std::string& path, const CancelToken& cancel) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorKind::io, path + ": cannot open input: " + std::strerror(errno));
  }
  std::string text;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  for (;;) {
    cancel.check();
    const std::size_t at = text.size();
    // Within the reserved size (growing past it would copy the whole text): at its end,
    // only a file that grew since reads on.
    const std::size_t room = text.capacity() - at;
    if (room == 0 && in.peek() == std::char_traits<char>::eof()) break;
    const std::size_t want = room > 0 ? std::min(room, kFileChunk) : kFileChunk;
    text.resize(at + want);
    in.read(text.data() + at, static_cast<std::streamsize>(want));
    const auto got = static_cast<std::size_t>(in.gcount());
    text.resize(at + got);
    if (got < want) break;
  }
  if (in.bad()) throw Error(ErrorKind::io, path + ": read error");
  return text;
}

bool file_looks_like_json(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::io, path + ": cannot open input: " + std::strerror(errno));
  // A UTF-8 byte-order mark may come first (editors on Windows write one).
  std::array<char, 3> bom{};
  in.read(bom.data(), bom.size());
  if (in.gcount() != 3 || std::string_view(bom.data(), bom.size()) != "\xEF\xBB\xBF") {
    in.clear();
    in.seekg(0);
  }
  char c = 0;
  while (in.get(c)) {
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return c == '{';
  }
  return false;
}

}  // namespace shbake::io
