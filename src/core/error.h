// SPDX-License-Identifier: MIT
// The one error model of the shbake library: every failure is a shbake::Error carrying an
// ErrorKind; only the CLI's main() maps kinds to process exit codes (src/cli/exit_codes.h).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace shbake {

/// What went wrong, from the point of view of the person running the tool.
enum class ErrorKind {
  invalid_argument,  ///< an option value is out of range or malformed (a usage error)
  io,                ///< a file could not be opened, read or written
  invalid_input,     ///< a file was read but its content is not what was expected
  unsupported,       ///< valid input that this version cannot handle
  limit,             ///< input exceeds a configured resource limit (e.g. --max-pixels)
  internal,          ///< a bug: an invariant of the library does not hold
};

/// Short lower-case name of a kind ("io", "invalid input", ...), used in messages.
std::string_view error_kind_name(ErrorKind kind) noexcept;

/// Library exception. The message names the file or operation, the stage and what was
/// expected, on one line, e.g. "sky.exr: reading scanlines 0-63: unexpected end of file".
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace shbake
