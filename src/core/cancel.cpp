// SPDX-License-Identifier: MIT
#include "core/cancel.h"

#include <csignal>

namespace shbake {
namespace {

std::string cancel_message(int signal) {
  switch (signal) {
    case SIGINT: return "interrupted by SIGINT";
    case SIGTERM: return "terminated by SIGTERM";
    default: return "stopped by signal " + std::to_string(signal);
  }
}

}  // namespace

Cancelled::Cancelled(int signal) : signal_(signal), message_(cancel_message(signal)) {}

}  // namespace shbake
