// SPDX-License-Identifier: MIT
// shbake verify: the error of a coefficient or irradiance file against its environment map.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "bake/verify.h"
#include "cli/choice.h"
#include "cli/command.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "io/files.h"
#include "io/verify_report.h"
#include "targets/targets.h"

namespace shbake::cli {
namespace {

struct VerifyArgs {
  bake::MapInput input;
  std::string sh_file;
  std::string target_axes;
  bake::VerifyOptions options;
  bool json = false;
  std::string output = "-";
  std::optional<double> max_error;
};

void run_verify(const VerifyArgs& args, const Diagnostics& diag) {
  record_map_inputs(diag, args.input);
  record_input(diag, args.sh_file);
  bake::VerifyOptions options = args.options;
  options.exec.cancel = diag.cancel;
  if (!args.target_axes.empty()) options.file.target_axes = Axes::parse(args.target_axes);
  const bake::VerifyResult result = bake::verify_map(args.input, args.sh_file, options);
  for (const auto& n : result.notes) diag.note(n);
  for (const auto& w : result.warnings) diag.warn(w);
  const io::VerifyDocument& doc = result.document;
  record_lmax(diag, doc.file.lmax);
  write_output(diag, args.output, args.json ? io::format_verify_json(doc) : io::format_verify_text(doc));
  if (args.max_error) {
    const auto& m = doc.irradiance.max_relative;
    const double worst = std::max({m[0], m[1], m[2]});
    if (!(worst <= *args.max_error)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "irradiance max relative error %.4g exceeds --max-error %.4g", worst,
                    *args.max_error);
      throw CheckFailed(args.sh_file + ": " + buf);
    }
  }
}

}  // namespace

Command setup_verify(CLI::App& parent) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* app = parent.add_subcommand(
      "verify", "Measure the error of a coefficient, irradiance or engine-target file against brute force on its map");
  app->add_option_function<std::vector<std::string>>(
         "INPUT",
         [args](const std::vector<std::string>& files) {
           if (files.size() != 2 && files.size() != 7) {
             throw CLI::ValidationError("INPUT", "give the map (one image, or six face images) and then the "
                                                 "coefficient, irradiance or engine-target file");
           }
           args->sh_file = files.back();
           args->input.path = files.front();
           args->input.face_paths.clear();
           if (files.size() == 7) args->input.face_paths.assign(files.begin(), files.end() - 1);
         },
         "The environment map (or six face images, or a name holding {face}), then the coefficient "
         "(kind radiance), irradiance or engine-target file")
      ->required()
      ->expected(2, 7)
      ->type_name("MAP... FILE");
  std::vector<std::pair<std::string, std::optional<targets::Target>>> target_words;
  for (const auto& [word, target] : targets::engine_target_words()) target_words.emplace_back(word, target);
  add_choice(*app, "--target", args->options.file.target, target_words,
             "Read FILE as this engine target's file (refused if it is laid out as another's)");
  app->add_option("--target-axes", args->target_axes,
                  "The frame of a target file that records none (filament's sh.txt): the --target-axes it "
                  "was written with")
      ->default_str("preset");
  app->add_flag("--divide-by-pi", args->options.file.divide_by_pi,
                "A directx file that does not say its scale holds E/pi (--divide-by-pi when written)");
  app->add_flag("--json", args->json, "Write the report as JSON (formats/verify.schema.json)");
  app->add_option("-o,--output", args->output, "Where the report goes")->default_str("-")->type_name("FILE");
  app->add_option("--normals", args->options.normals,
                  "Fibonacci normals at which irradiance is compared")
      ->transform(integer_in(1, 1 << 22))
      ->default_str(std::to_string(args->options.normals));
  app->add_option("--reference-level", args->options.max_level,
                  "Finest cell grid of the brute-force irradiance, 2^(k+1) x 2^k cells")
      ->transform(integer_in(0, envmap::kMaxReferenceLevel))
      ->default_str(std::to_string(args->options.max_level));
  app->add_option_function<double>(
         "--max-error", [args](double v) { args->max_error = v; },
         "Exit with status 7 after the report when the irradiance max relative error exceeds this")
      ->check(non_negative_number());
  add_map_input_options(*app, args->input);
  add_exec_options(*app, args->options.exec);
  add_output_options(*app);
  return {app, [args](const Diagnostics& diag) { run_verify(*args, diag); }};
}

}  // namespace shbake::cli
