// SPDX-License-Identifier: MIT
// shbake entry point: parses the command line, runs one subcommand, and maps library
// errors to the exit codes of exit_codes.h. The only place that ends the process.
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "core/error.h"
#include "core/version.h"

namespace shbake::cli {

void Diagnostics::warn(const std::string& message) const {
  if (!quiet) std::cerr << "shbake " << command << ": warning: " << message << '\n';
}

void Diagnostics::note(const std::string& message) const {
  if (!quiet) std::cerr << "shbake " << command << ": note: " << message << '\n';
}

namespace {

int fail(const std::string& command, const std::string& message, ExitCode code) {
  std::cerr << "shbake" << (command.empty() ? "" : " " + command) << ": error: " << message
            << '\n';
  if (code == ExitCode::usage) {
    std::cerr << "See 'shbake" << (command.empty() ? "" : " " + command) << " --help'.\n";
  }
  return static_cast<int>(code);
}

std::string parsed_command_name(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name();
  return {};
}

int run(int argc, char** argv) {
  CLI::App app{"Bake HDR environment maps into spherical-harmonics assets.", "shbake"};
  app.set_version_flag("--version", std::string(kToolName) + " " + kToolVersion,
                       "Print the version and exit");
  app.require_subcommand(1, 1);
  app.fallthrough(false);

  std::vector<Command> commands;
  commands.push_back(setup_project(app));
  commands.push_back(setup_rotate(app));
  commands.push_back(setup_rotation_table(app));
  commands.push_back(setup_info(app));
  commands.push_back(setup_irradiance(app));
  commands.push_back(setup_verify(app));
  commands.push_back(setup_preview(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    return fail(parsed_command_name(app), e.what(), ExitCode::usage);
  }

  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    const Diagnostics diag{c.app->get_name(), false};
    try {
      c.run(diag);
      return static_cast<int>(ExitCode::ok);
    } catch (const Error& e) {
      return fail(diag.command, e.what(), exit_code_for(e.kind()));
    } catch (const CheckFailed& e) {
      return fail(diag.command, e.what(), ExitCode::check_failed);
    } catch (const std::bad_alloc&) {
      return fail(diag.command, "out of memory", ExitCode::limit);
    } catch (const std::exception& e) {
      return fail(diag.command, std::string("internal error: ") + e.what(), ExitCode::internal);
    }
  }
  return fail("", "no command given", ExitCode::usage);
}

}  // namespace
}  // namespace shbake::cli

int main(int argc, char** argv) { return shbake::cli::run(argc, argv); }
