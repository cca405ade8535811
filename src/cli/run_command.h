// SPDX-License-Identifier: MIT
// Runs one parsed subcommand with the plumbing every command shares: -q and -v, the run
// record (cli/output_options.h), the error-to-exit-code mapping, and at the end the depfile
// (success only) and the report (always, failed runs included).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/cancel.h"
#include "io/files.h"

namespace shbake::cli {

struct GlobalFlags {
  bool quiet = false;
  bool verbose = false;
};

/// -q,--quiet and -v,--verbose on the top-level app (given before the command).
void add_global_flags(CLI::App& app, GlobalFlags& flags);

/// Prints "shbake[ <command>]: error: <message>" (and, for usage errors, where to find
/// help) on stderr and returns the exit code.
int fail(const std::string& command, const std::string& message, ExitCode code);

/// What main gives a run so that it can be stopped (cli/signals.h).
struct RunControl {
  CancelToken cancel{};
  io::TempRegistry* temps = nullptr;
};

/// Runs `command` (already parsed) and returns the process exit code. `arguments` is the
/// command line after the program name, for the report. A run stopped through
/// control.cancel removes every registered temporary file, writes no report or depfile,
/// prints one line and returns 128 + the signal number.
int run_command(const Command& command, const GlobalFlags& flags,
                std::vector<std::string> arguments, const RunControl& control);

}  // namespace shbake::cli
