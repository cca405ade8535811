// SPDX-License-Identifier: MIT
// shbake irradiance: environment map or radiance coefficient JSON -> irradiance JSON.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "bake/irradiance.h"
#include "cli/choice.h"
#include "cli/command.h"
#include "cli/irradiance_representations.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "cli/target_outputs.h"
#include "core/axes.h"
#include "core/error.h"
#include "io/files.h"
#include "io/irradiance_json.h"
#include "sh/coeffs.h"
#include "targets/targets.h"

namespace shbake::cli {
namespace {

struct IrradianceArgs {
  bake::MapInput input;
  bake::IrradianceOptions options;
  std::string axes = "x,y,z";
  TargetOutputArgs out;  ///< -o, --target, --target-axes, --native-output, --shader, --shader-output
  bool extract_sun = false;
  envmap::SunOptions sun;
  RepresentationArgs representation;
};

/// The representation run of these arguments; flags that do not apply are listed.
RepresentationRun representation_run(const IrradianceArgs& args) {
  RepresentationRun run{args.input, args.out, Axes::parse(args.axes), args.options.exec, args.options.lmax,
                        args.sun, args.options.divide_by_pi, {}};
  if (args.options.window.kind != sh::WindowKind::none) run.conflicting.push_back("--window (use NAME+WINDOW)");
  return run;
}

// The one warning line of a result that misleads (bake/irradiance_check.h), with the
// remedies the run did not use.
std::string misleading_warning(const IrradianceArgs& args, const io::ErrorEstimateRecord& e) {
  const double mean = e.mean_relative, worst = e.max_relative;
  const double low = e.minimum.empty() ? 0.0 : *std::min_element(e.minimum.begin(), e.minimum.end());
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: lmax %d misleads here: its irradiance is off by %.3g %% on average (%.3g %% at worst) "
                "against the map's own%s",
                args.input.path.c_str(), args.options.lmax, 100.0 * mean, 100.0 * worst,
                low < 0.0 ? ", and goes negative" : "");
  std::string remedies;
  if (!args.extract_sun) remedies += "--extract-sun, ";
  if (args.options.window.kind == sh::WindowKind::none) remedies += "--window nonnegative, ";
  remedies += "a higher --lmax";
  return std::string(buf) + "; try " + remedies + " (figures in error_estimate)";
}

void run_irradiance(const IrradianceArgs& args, const Diagnostics& diag) {
  if (representation_mode(args.representation)) {
    run_representations(args.representation, representation_run(args), diag);
    return;
  }
  bake::IrradianceOptions options = args.options;
  options.exec.cancel = diag.cancel;
  options.axes = Axes::parse(args.axes);
  if (args.extract_sun) options.sun = args.sun;
  const std::vector<TargetOutput> outputs = plan_target_outputs(
      args.out, [&](const bake::TargetRequest& r) { bake::check_request(options, r, args.out.shader.has_value()); },
      diag);

  const bool from_coefficients = io::file_looks_like_json(args.input.path);
  if (from_coefficients) {
    record_input(diag, args.input.path);
  } else {
    record_map_inputs(diag, args.input);
  }
  record_lmax(diag, options.lmax);
  // Read and projected once, whatever the number of targets.
  bake::IrradianceBake result = from_coefficients
                                    ? bake::irradiance_from_coeff_file(args.input.path, options)
                                    : bake::irradiance_from_map(args.input, options);
  for (const auto& n : result.notes) diag.note(n);
  for (const auto& w : result.warnings) diag.warn(w);
  if (result.document.error_estimate && result.document.error_estimate->misleads) {
    diag.warn(misleading_warning(args, *result.document.error_estimate));
  }
  if (result.texels.negative > 0) {
    diag.warn(args.input.path + ": " + std::to_string(result.texels.negative) +
              " negative texel values (policy " +
              std::string(envmap::policy_name(args.input.texels.negative)) + ")");
  }
  write_target_outputs(
      args.out, outputs,
      [&](const TargetOutput& out) {
        TargetTexts t{bake::output_text(result, options, out.request), {}};
        if (args.out.shader) t.shader = bake::shader_text(result, options, out.request, *args.out.shader);
        return t;
      },
      [&] { return io::format_irradiance_json(result.document, diag.cancel); }, diag);
}

// --extract-sun and the detection settings of envmap/sun.h.
void add_sun_options(CLI::App& app, IrradianceArgs& args) {
  app.add_flag("--extract-sun", args.extract_sun,
               "Remove compact bright sources from the map and output them as analytic lights");
  app.add_option("--sun-threshold", args.sun.threshold_ratio,
                 "Candidate texels have luminance >= this times the median")
      ->check(positive_number())
      ->default_str("1000");
  app.add_option("--sun-min-flux", args.sun.min_flux_fraction,
                 "A light carries at least this fraction of the map's luminous flux")
      ->check(number_in(0.0, 1.0))
      ->default_str("0.05");
  app.add_option("--sun-max-solid-angle", args.sun.max_solid_angle_fraction,
                 "A light covers at most this fraction of the sphere")
      ->check(number_in(1e-12, 1.0))
      ->default_str("0.001");
}

// --target, --target-axes and --native-output (cli/target_outputs.h).
void add_target_options(CLI::App& app, TargetOutputArgs& out) {
  add_choice_list(app, "--target", out.targets, targets::target_words(),
                 "Write the numbers in an engine's convention (frame, sign, pre-scaling, layout); repeat it "
                 "or give a comma list for several targets from one projection, with {target} in -o");
  app.add_option("--target-axes", out.target_axes,
                 "Replace the target's preset frame: a signed permutation from shbake's frame")
      ->default_str("preset");
  app.add_option("--native-output", out.native_output,
                 "Also write the native irradiance JSON (all records) to this file")
      ->type_name("FILE");
}

}  // namespace

Command setup_irradiance(CLI::App& parent) {
  auto args = std::make_shared<IrradianceArgs>();
  CLI::App* app = parent.add_subcommand(
      "irradiance",
      "Irradiance SH (E_lm = A_l L_lm), Ramamoorthi-Hanrahan matrices and engine-ready outputs");
  app->add_option("INPUT", args->input.path,
                  "Environment map, or a radiance coefficient JSON written by shbake project")
      ->required()
      ->type_name("FILE");
  app->add_option("-o,--output", args->out.output,
                  "Output file, or - for stdout; {target} in it stands for each --target's name")
      ->required()
      ->type_name("FILE");
  app->add_option("--lmax", args->options.lmax, "Highest SH degree of the irradiance")
      ->transform(integer_in(0, sh::kMaxLmax))
      ->default_str("2");
  app->add_option("--axes", args->axes,
                  "Re-express map directions in another frame: a signed permutation such as "
                  "-x,-y,z (maps only)")
      ->default_str("x,y,z");
  app->add_flag("--divide-by-pi", args->options.divide_by_pi,
                "Write E/pi (kind irradiance_over_pi: Lambertian radiance for albedo 1)");
  add_choice(*app, "--window", args->options.window.kind, sh::window_kinds(),
             "Band window; nonnegative searches the smallest sinc4 window with E >= 0; nonnegative-fit "
             "is the least-squares nearest irradiance with E >= 0 (lmax <= 8)");
  app->add_option("--window-width", args->options.window.width,
                  "Width w of hann, lanczos and sinc4 (bands l >= w are removed)")
      ->check(positive_number())
      ->default_str("lmax+1");
  app->add_option("--window-strength", args->options.window.strength,
                  "Duration t of the gaussian window exp(-t l(l+1))")
      ->check(non_negative_number())
      ->default_str("1/(lmax(lmax+1))");
  app->add_option_function<std::string>(
         "--shader",
         [args](const std::string& lang) {
           args->out.shader = lang == "hlsl" ? io::ShaderLanguage::hlsl : io::ShaderLanguage::glsl;
         },
         "Also write a GLSL or HLSL snippet evaluating the output (matrix and coefficient forms)")
      ->check(CLI::IsMember({"glsl", "hlsl"}))
      ->type_name("glsl|hlsl");
  app->add_option("--shader-output", args->out.shader_output,
                  "Where the snippet goes, {target} for each target's (default: the output's name with "
                  ".glsl or .hlsl)")
      ->type_name("FILE");
  add_sun_options(*app, *args);
  add_target_options(*app, args->out);
  add_representation_options(*app, args->representation);
  add_map_input_options(*app, args->input);
  add_quality_options(*app, args->input.quality);
  add_exec_options(*app, args->options.exec);
  add_output_options(*app);
  return {app, [args](const Diagnostics& diag) { run_irradiance(*args, diag); }};
}

}  // namespace shbake::cli
