// SPDX-License-Identifier: MIT
// The output files of `shbake irradiance` for its targets (--target, repeatable, with
// {target} in -o and --shader-output; --target-axes; --native-output; --shader): shared by
// the plain bake (cmd_irradiance.cpp) and the representation run
// (irradiance_representations.cpp), checked and claimed before any work.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bake/irradiance.h"
#include "cli/command.h"
#include "io/shader_text.h"
#include "targets/targets.h"

namespace shbake::cli {

struct TargetOutputArgs {
  std::vector<targets::Target> targets;  ///< in the order given; empty: native
  std::string output;                    ///< -o, may hold {target}
  std::string target_axes;               ///< empty: each target's preset frame
  std::string native_output;
  std::optional<io::ShaderLanguage> shader;
  std::string shader_output;             ///< empty: next to each -o file
};

/// What one target of the run writes.
struct TargetOutput {
  bake::TargetRequest request;
  std::string path;         ///< -o, expanded
  std::string shader_path;  ///< with --shader
};

/// The targets of the run and the files each writes: with several targets -o (and
/// --shader-output) must name one file per target; --target-axes goes with one target;
/// --native-output is one file. `check` refuses a request before any work (it throws).
/// Throws Error(invalid_argument) for the mixes above and for claims that collide.
std::vector<TargetOutput> plan_target_outputs(const TargetOutputArgs& args,
                                              const std::function<void(const bake::TargetRequest&)>& check,
                                              const Diagnostics& diag);

/// What one target of the run writes: its -o file's bytes and, with --shader, the snippet's.
struct TargetTexts {
  std::string primary;
  std::string shader;
};

/// Writes the run's files as one group: every target's -o file first, then --native-output
/// (`native`, made only when that is given), then the snippets; a failure leaves every one
/// of them as it was. -o - (standard output, which cannot be taken back) is written after
/// them. `text` gives a target's bytes.
void write_target_outputs(const TargetOutputArgs& args, const std::vector<TargetOutput>& outputs,
                          const std::function<TargetTexts(const TargetOutput&)>& text,
                          const std::function<std::string()>& native, const Diagnostics& diag);

/// The snippet's default path: `output` with the extension .glsl or .hlsl. Throws
/// Error(invalid_argument) for "-".
std::string default_shader_path(const std::string& output, io::ShaderLanguage language);

}  // namespace shbake::cli
