// SPDX-License-Identifier: MIT
// shbake project: environment map -> radiance SH coefficient JSON.
#include <memory>
#include <string>

#include "bake/project_map.h"
#include "cli/choice.h"
#include "cli/command.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/progress.h"
#include "cli/ranges.h"
#include "core/axes.h"
#include "core/rotation.h"
#include "io/coeff_json.h"
#include "sh/coeffs.h"

namespace shbake::cli {
namespace {

struct ProjectArgs {
  bake::MapInput input;
  envmap::ProjectOptions project;
  std::string axes = "x,y,z";
  std::vector<std::string> rotations;
  bake::PipelineOptions pipeline;
  std::string output;
};

void run_project(const ProjectArgs& args, const Diagnostics& diag) {
  envmap::ProjectOptions options = args.project;
  options.exec.cancel = diag.cancel;
  options.axes = Axes::parse(args.axes);
  std::vector<RotationSpec> rotations;
  for (const auto& r : args.rotations) rotations.push_back(parse_rotation(r));
  record_map_inputs(diag, args.input);
  record_lmax(diag, options.lmax);
  Progress progress(diag.progress, diag.quiet, diag.command, 1.0);
  progress.start_item(args.input.path, 0, 1, 1.0);
  bake::ProjectedMap result = bake::project_map(
      args.input, options, rotations,
      [&](const envmap::Layout& layout, int y0, int rows, std::span<const float>) {
        progress.update(static_cast<double>(y0 + rows) / layout.height());
      },
      args.pipeline);
  progress.finish_item("done");
  progress.clear();
  for (const auto& n : result.notes) diag.note(n);
  for (const auto& w : result.warnings) diag.warn(w);
  if (result.texels.negative > 0) {
    diag.warn(result.negative_file + ": " + std::to_string(result.texels.negative) +
              " negative texel values (first at pixel (" +
              std::to_string(result.texels.first_negative.x) + ", " +
              std::to_string(result.texels.first_negative.y) + "), policy " +
              std::string(envmap::policy_name(args.input.texels.negative)) + ")");
  }
  write_output(diag, args.output, io::format_coeff_json(result.document, diag.cancel));
}

}  // namespace

Command setup_project(CLI::App& parent) {
  auto args = std::make_shared<ProjectArgs>();
  CLI::App* app = parent.add_subcommand(
      "project", "Project an environment map onto real SH and write the coefficient JSON");
  add_map_input_argument(*app, args->input);
  app->add_option("-o,--output", args->output, "Output JSON file, or - for stdout")
      ->required()
      ->type_name("FILE");
  app->add_option("--lmax", args->project.lmax, "Highest SH degree to compute")
      ->transform(integer_in(0, sh::kMaxLmax))
      ->default_str("2");
  app->add_option("--axes", args->axes,
                  "Re-express directions in another frame: a signed permutation such as "
                  "-x,-y,z or x,z,-y")
      ->default_str("x,y,z");
  add_rotation_option(*app, args->rotations,
                      "Then rotate directions: quat:W,X,Y,Z, axis-angle-deg:X,Y,Z,A, "
                      "zyz-deg:A,B,C, matrix:M00,...,M22 or axes:SPEC (repeatable; applied in order)");
  add_choice(*app, "--method", args->pipeline.method, envmap::projection_methods(),
             "How to sum the projection: per-texel (any layout), separable (lat-long maps "
             "only; much faster, most at high lmax), row-kernel (lat-long, lmax <= 4, near "
             "memory bandwidth), or auto (the fastest that applies)");
  add_map_input_options(*app, args->input);
  add_quality_options(*app, args->input.quality);
  add_exec_options(*app, args->project.exec);
  add_output_options(*app);
  return {app, [args](const Diagnostics& diag) { run_project(*args, diag); }};
}

}  // namespace shbake::cli
