// SPDX-License-Identifier: MIT
// shbake preview: PNG and EXR images of a map, its SH and the irradiance error.
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "bake/preview.h"
#include "cli/command.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "core/error.h"
#include "io/preview_files.h"

namespace shbake::cli {
namespace {

struct PreviewArgs {
  bake::MapInput input;
  std::optional<std::string> sh_file;
  bake::PreviewOptions options;
  bool lmax_given = false;
  std::string output;
};

void run_preview(const PreviewArgs& args, const Diagnostics& diag) {
  if (args.sh_file && args.lmax_given) {
    throw Error(ErrorKind::invalid_argument,
                "--lmax applies when the map is projected; " + *args.sh_file + " has its own lmax");
  }
  for (const std::string& f : io::preview_file_paths(args.output, bake::kPreviewImageNames)) {
    claim_output(diag, "the preview file", f);
  }
  record_map_inputs(diag, args.input);
  if (args.sh_file) record_input(diag, *args.sh_file);
  if (args.options.material) record_input(diag, *args.options.material);
  bake::PreviewOptions options = args.options;
  options.exec.cancel = diag.cancel;
  bake::PreviewResult result = bake::make_preview(args.input, args.sh_file, options);
  record_lmax(diag, result.document.lmax);
  for (const auto& n : result.notes) diag.note(n);
  for (const auto& w : result.warnings) diag.warn(w);
  const std::vector<io::OutputFile> files =
      io::encode_preview(args.output, std::move(result.document), diag.cancel);
  const bool created = io::create_output_folder(args.output);
  try {
    write_outputs(diag, files);
  } catch (...) {
    if (created) io::remove_empty_folder(args.output);
    throw;
  }
}

}  // namespace

Command setup_preview(CLI::App& parent) {
  auto args = std::make_shared<PreviewArgs>();
  CLI::App* app = parent.add_subcommand(
      "preview", "PNG and EXR images of a map, its SH reconstruction, the irradiance and its error");
  app->add_option_function<std::vector<std::string>>(
         "INPUT",
         [args](const std::vector<std::string>& files) {
           if (files.empty() || files.size() > 7 || files.size() == 3 || files.size() == 4 || files.size() == 5) {
             throw CLI::ValidationError("INPUT", "give the map (one image, or six face images), then optionally "
                                                 "a coefficient or irradiance JSON");
           }
           std::vector<std::string> map = files;
           args->sh_file.reset();
           if (files.size() == 2 || files.size() == 7) {
             args->sh_file = map.back();
             map.pop_back();
           }
           args->input.path = map.front();
           args->input.face_paths.clear();
           if (map.size() == 6) args->input.face_paths = map;
         },
         "The environment map (or six face images, or a name holding {face}), then optionally the "
         "coefficient (kind radiance) or irradiance JSON; without it the map is projected")
      ->required()
      ->expected(1, 7)
      ->type_name("MAP... [FILE]");
  app->add_option("-o,--output", args->output, "Folder for the images and preview.json (created if missing)")
      ->required()
      ->type_name("DIR");
  app->add_option_function<int>(
         "--lmax",
         [args](int v) {
           args->options.lmax = v;
           args->lmax_given = true;
         },
         "Without a coefficient file: the degree of the map's own projection (default 2, or the "
         "--material texture's lmax)")
      ->transform(integer_in(0, sh::kMaxLmax));
  app->add_option("--width", args->options.width, "Width of the lat-long images (height is half of it)")
      ->transform(integer_in(8, 16384))
      ->default_str(std::to_string(args->options.width));
  app->add_option("--sphere-size", args->options.sphere_size,
                  "Size of each sphere view; the sphere images are twice as wide")
      ->transform(integer_in(8, 8192))
      ->default_str(std::to_string(args->options.sphere_size));
  app->add_option_function<double>(
         "--exposure", [args](double v) { args->options.exposure = v; },
         "Exposure of the PNG images in stops (default: the map's mean maps to 0.18)")
      ->type_name("STOPS");
  app->add_option_function<std::string>(
         "--material", [args](const std::string& v) { args->options.material = v; },
         "The sidecar JSON of a BRDF texture from shbake brdf: adds the material's glossy spheres (the run-time "
         "shader's formula), their brute-force reference and the error between them")
      ->type_name("SIDECAR");
  app->add_option("--glossy-reference-level", args->options.glossy_level,
                  "Cell grid of the glossy brute force, 2^(k+1) x 2^k cells (its cost grows as 4^k)")
      ->transform(integer_in(0, brdf::kMaxGlossyLevel))
      ->default_str(std::to_string(args->options.glossy_level));
  app->add_option("--reference-level", args->options.max_level,
                  "Finest cell grid of the brute-force irradiance, 2^(k+1) x 2^k cells")
      ->transform(integer_in(0, envmap::kMaxReferenceLevel))
      ->default_str(std::to_string(args->options.max_level));
  app->add_option_function<std::int64_t>(
         "--max-memory", [args](std::int64_t mib) { args->options.max_memory = mib << 20; },
         "Refuse, before reading anything, a preview whose images and brute-force cells would need "
         "more than this many MiB (estimated: see shbake-preview(1))")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 30))
      ->type_name("MIB")
      ->default_str(std::to_string(bake::kDefaultPreviewMemory >> 20));
  add_map_input_options(*app, args->input);
  add_exec_options(*app, args->options.exec);
  add_output_options(*app);
  return {app, [args](const Diagnostics& diag) { run_preview(*args, diag); }};
}

}  // namespace shbake::cli
