// SPDX-License-Identifier: MIT
// Whole-file helpers: hashing inputs and writing outputs atomically.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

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

struct WriteOptions {
  /// Leave an existing regular file that already holds exactly `bytes` untouched, mtime
  /// included, so that build systems comparing timestamps (Ninja `restat = 1`, Make) see
  /// the output as unchanged and skip what depends on it. Costs one read of the old file
  /// when its size matches.
  bool keep_identical = false;
};

enum class WriteOutcome {
  written,    ///< the file was (re)written
  unchanged,  ///< keep_identical: the file already held these bytes and was not touched
};

/// write_file_atomically with options; stdout ("-") is always written.
WriteOutcome write_file_atomically(const std::string& path, std::string_view bytes,
                                   const WriteOptions& options);

/// Makes `dir` (and its parents) a folder for outputs: true if it had to be created, false
/// if it was one already. Throws Error(io) if it is something else or cannot be created.
bool create_output_folder(const std::string& dir);

/// Removes `dir` if it is an empty folder (undoing create_output_folder after a failure);
/// never throws.
void remove_empty_folder(const std::string& dir) noexcept;

/// One file of a group written together.
struct OutputFile {
  std::string path;   ///< a file path ("-" is refused: a group cannot share stdout)
  std::string bytes;
};

/// Writes a group of files (e.g. a texture and its sidecar) as one step: each file that
/// changes is first written in full to a temporary file in its folder, and only when all of
/// them are written are they renamed into place, so a failure before the renames leaves
/// none of them. Outcomes are in the order of `files`. Throws Error(io) naming the file and
/// the step, Error(invalid_argument) for "-".
std::vector<WriteOutcome> write_files_atomically(std::span<const OutputFile> files,
                                                 const WriteOptions& options);

}  // namespace shbake::io
