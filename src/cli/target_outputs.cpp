// SPDX-License-Identifier: MIT
#include "cli/target_outputs.h"

#include <filesystem>
#include <string_view>

#include "cli/output_options.h"
#include "core/error.h"

namespace shbake::cli {
namespace {

constexpr std::string_view kTargetField = "{target}";

bool names_targets(const std::string& path) { return path.find(kTargetField) != std::string::npos; }

// `pattern` with every {target} replaced by the target's name.
std::string expand_target(std::string pattern, targets::Target target) {
  const std::string_view name = targets::target_info(target).name;
  for (std::size_t at = pattern.find(kTargetField); at != std::string::npos;
       at = pattern.find(kTargetField, at + name.size())) {
    pattern.replace(at, kTargetField.size(), name);
  }
  return pattern;
}

}  // namespace

std::string default_shader_path(const std::string& output, io::ShaderLanguage language) {
  if (output == "-") {
    throw Error(ErrorKind::invalid_argument, "--shader with -o -: give --shader-output FILE");
  }
  std::filesystem::path p(output);
  p.replace_extension(language == io::ShaderLanguage::glsl ? ".glsl" : ".hlsl");
  return p.string();
}

void write_target_outputs(const TargetOutputArgs& args, const std::vector<TargetOutput>& outputs,
                          const std::function<TargetTexts(const TargetOutput&)>& text,
                          const std::function<std::string()>& native, const Diagnostics& diag) {
  std::vector<io::OutputFile> files, shaders;
  std::string to_stdout;
  for (const TargetOutput& out : outputs) {
    TargetTexts t = text(out);
    if (out.path == "-") {
      to_stdout = std::move(t.primary);
    } else {
      files.push_back({out.path, std::move(t.primary)});
    }
    if (args.shader) shaders.push_back({out.shader_path, std::move(t.shader)});
  }
  if (!args.native_output.empty()) files.push_back({args.native_output, native()});
  for (io::OutputFile& s : shaders) files.push_back(std::move(s));
  if (!files.empty()) write_outputs(diag, files);
  if (args.output == "-") write_output(diag, args.output, to_stdout);
}

std::vector<TargetOutput> plan_target_outputs(const TargetOutputArgs& args,
                                              const std::function<void(const bake::TargetRequest&)>& check,
                                              const Diagnostics& diag) {
  std::vector<targets::Target> list = args.targets;
  if (list.empty()) list.push_back(targets::Target::native);
  const std::string count = std::to_string(list.size()) + " targets";
  if (list.size() > 1 && !names_targets(args.output)) {
    throw Error(ErrorKind::invalid_argument, "-o " + args.output + ": one file for " + count +
                                                 "; put {target} in it, e.g. -o 'sky.{target}.json'");
  }
  if (list.size() > 1 && !args.shader_output.empty() && !names_targets(args.shader_output)) {
    throw Error(ErrorKind::invalid_argument, "--shader-output " + args.shader_output + ": one file for " + count +
                                                 "; put {target} in it, or leave it out for -o's name");
  }
  if (list.size() > 1 && !args.target_axes.empty()) {
    throw Error(ErrorKind::invalid_argument, "--target-axes replaces one target's frame; give it with one --target");
  }
  if (names_targets(args.native_output)) {
    throw Error(ErrorKind::invalid_argument, "--native-output " + args.native_output +
                                                 ": the native file is one for every target; {target} is "
                                                 "expanded in -o and --shader-output only");
  }
  std::vector<TargetOutput> outputs;
  for (const targets::Target t : list) {
    TargetOutput out;
    out.request.target = t;
    if (!args.target_axes.empty()) out.request.axes = Axes::parse(args.target_axes);
    check(out.request);
    out.path = expand_target(args.output, t);
    if (names_targets(args.output)) claim_output(diag, "-o", out.path);
    if (args.shader && args.shader_output.empty()) {
      out.shader_path = default_shader_path(out.path, *args.shader);
      claim_output(diag, "the shader snippet", out.shader_path);
    } else if (args.shader) {
      out.shader_path = expand_target(args.shader_output, t);
      if (names_targets(args.shader_output)) claim_output(diag, "--shader-output", out.shader_path);
    }
    outputs.push_back(std::move(out));
  }
  return outputs;
}

}  // namespace shbake::cli
