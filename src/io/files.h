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

/// Writes `bytes` to `path` so that readers only ever see the old file or the complete new
/// one: the data goes to a uniquely named temporary file in the same folder, is flushed,
/// and is renamed over `path`. On any failure the temporary file is removed and
/// Error(io) names the path and the step that failed. path "-" writes to stdout.
void write_file_atomically(const std::string& path, std::string_view bytes);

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

}  // namespace shbake::io
