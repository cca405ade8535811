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

}  // namespace shbake::io
