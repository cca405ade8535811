// SPDX-License-Identifier: MIT
// shbake entry point: turns SIGINT and SIGTERM into a request to stop (signals.h), parses
// the command line, runs one subcommand, and maps library errors to the exit codes of
// exit_codes.h. The only place that ends the process (besides a second signal's default
// action, signals.h).
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "cli/run_command.h"
#include "cli/signals.h"
#include "core/version.h"

namespace shbake::cli {
namespace {

std::string parsed_command_name(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name();
  return {};
}

int run(int argc, char** argv, const RunControl& control) {
  CLI::App app{"Bake HDR environment maps into spherical-harmonics assets.", "shbake"};
  app.set_version_flag("--version", std::string(kToolName) + " " + kToolVersion,
                       "Print the version and exit");
  app.require_subcommand(1, 1);
  app.fallthrough(false);
  GlobalFlags flags;
  add_global_flags(app, flags);

  std::vector<Command> commands;
  commands.push_back(setup_project(app));
  commands.push_back(setup_rotate(app));
  commands.push_back(setup_rotation_table(app));
  commands.push_back(setup_info(app));
  commands.push_back(setup_irradiance(app));
  commands.push_back(setup_brdf(app));
  commands.push_back(setup_bake(app));
  commands.push_back(setup_completion(app));
  commands.push_back(setup_verify(app));
  commands.push_back(setup_preview(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    return fail(parsed_command_name(app), e.what(), ExitCode::usage);
  }

  for (const Command& c : commands) {
    if (c.app->parsed()) {
      return run_command(c, flags, std::vector<std::string>(argv + 1, argv + argc), control);
    }
  }
  return fail("", "no command given", ExitCode::usage);
}

}  // namespace
}  // namespace shbake::cli

int main(int argc, char** argv) {
  // First, before any thread exists: SIGINT and SIGTERM become a request to stop.
  shbake::io::TempRegistry temps;
  const shbake::cli::SignalWatcher watcher(temps);
  return shbake::cli::run(argc, argv, {watcher.token(), &temps});
}
