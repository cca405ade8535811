// SPDX-License-Identifier: MIT
// What the two halves of io/files.h share (internal to src/io): files_input.cpp checks and
// reads inputs, files.cpp writes outputs atomically.
#pragma once

#include <cstddef>

#include <sys/types.h>

namespace shbake::io::file_common {

// Bytes per write(2) to a regular file or device, and per read of a whole input, with a
// cancel check between them: a few milliseconds of disk or page-cache bandwidth.
inline constexpr std::size_t kFileChunk = std::size_t{4} << 20;

/// What a file of this stat(2) mode is, for messages: "a directory", "a FIFO (named pipe)",
/// "a socket", "a character device", "a block device" or "not a regular file".
const char* file_type_name(mode_t mode);

}  // namespace shbake::io::file_common
