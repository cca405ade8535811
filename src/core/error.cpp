// SPDX-License-Identifier: MIT
#include "core/error.h"

namespace shbake {

std::string_view error_kind_name(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::invalid_argument: return "invalid argument";
    case ErrorKind::io: return "i/o error";
    case ErrorKind::invalid_input: return "invalid input";
    case ErrorKind::unsupported: return "unsupported";
    case ErrorKind::limit: return "limit exceeded";
    case ErrorKind::internal: return "internal error";
  }
  return "error";
}

}  // namespace shbake
