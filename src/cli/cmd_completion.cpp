// SPDX-License-Identifier: MIT
// shbake completion: a bash, zsh or fish completion script for the whole command line,
// generated from its CLI11 definition (cli/completion.h).
#include <memory>

#include "cli/choice.h"
#include "cli/command.h"
#include "cli/completion.h"
#include "io/files.h"

namespace shbake::cli {

Command setup_completion(CLI::App& parent) {
  auto shell = std::make_shared<Shell>(Shell::bash);
  CLI::App* app = parent.add_subcommand(
      "completion", "Print a shell completion script (bash, zsh or fish) on stdout");
  CLI::Option* opt = add_choice(*app, "SHELL", *shell,
                                {{"bash", Shell::bash}, {"zsh", Shell::zsh}, {"fish", Shell::fish}},
                                "The shell to complete for");
  opt->required()->default_str("");
  return {app, [shell, &parent](const Diagnostics&) {
            io::write_file_atomically("-", completion_script(describe_command_line(parent), *shell));
          }};
}

}  // namespace shbake::cli
