// SPDX-License-Identifier: MIT
// Whole-file helpers: hashing inputs and writing outputs atomically.
#pragma once

#include <string>
#include <string_view>

namespace shbake::io {

/// SHA-256 of a file's bytes as 64 hex digits. Throws Error(io) if it cannot be read.
std::string sha256_file(const std::string& path);

/// Reads a whole file. Throws Error(io) if it cannot be read.
std::string read_text_file(const std::string& path);

/// True if the first non-whitespace byte of the file is '{' (a JSON object; no image format
/// starts that way). Throws Error(io) if it cannot be read.
bool file_looks_like_json(const std::string& path);

/// Writes `bytes` to `path` so that readers only ever see the old file or the complete new
/// one: the data goes to a uniquely named temporary file in the same folder, is flushed,
/// and is renamed over `path`. On any failure the temporary file is removed and
/// Error(io) names the path and the step that failed. path "-" writes to stdout.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// A uniquely named, initially empty temporary file in the folder of `path`, for writers
/// that need a file name (e.g. an image library): write to temp_path(), then commit() renames
/// it over `path`. Destroying an uncommitted PendingFile removes the temporary file.
/// The constructor throws Error(io) if the folder is not writable (or `path` is a folder).
class PendingFile {
 public:
  explicit PendingFile(std::string path);
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;

  const std::string& temp_path() const noexcept { return temp_; }
  /// Sets the usual file mode (0666 less the umask), flushes and renames into place.
  /// Throws Error(io) naming `path` and the failed step.
  void commit();

 private:
  std::string path_;
  std::string temp_;
};

}  // namespace shbake::io
