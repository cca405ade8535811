// SPDX-License-Identifier: MIT
// Runs the shbake executable (or another program) and captures its output and exit code.
#pragma once

#include <string>
#include <vector>

namespace shbake::test {

struct RunResult {
  int exit_code = -1;  ///< the process's exit status, or 128 + signal number
  std::string out;
  std::string err;
};

/// Runs `program` with `args` (no shell), stdin from /dev/null.
RunResult run_program(const std::string& program, const std::vector<std::string>& args);

/// Runs the shbake binary under test.
RunResult run_shbake(const std::vector<std::string>& args);

/// Path of the shbake binary under test, and the source tree's root.
std::string shbake_exe();
std::string source_dir();

}  // namespace shbake::test
