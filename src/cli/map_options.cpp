// SPDX-License-Identifier: MIT
#include "cli/map_options.h"

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cli/choice.h"
#include "cli/ranges.h"

namespace shbake::cli {

CLI::Option* add_map_input_argument(CLI::App& app, bake::MapInput& input) {
  return app
      .add_option_function<std::vector<std::string>>(
          "INPUT",
          [&input](const std::vector<std::string>& files) {
            if (files.size() != 1 && files.size() != 6) {
              throw CLI::ValidationError("INPUT", "give one image, or six face images (+X, -X, "
                                                  "+Y, -Y, +Z, -Z) for --layout faces");
            }
            input.path = files.front();
            input.face_paths.clear();
            if (files.size() == 6) input.face_paths = files;
          },
          "Environment map (OpenEXR, Radiance HDR or any format OpenImageIO reads), or six face images; a name "
          "holding {face} stands for the six files with px, nx, py, ny, pz, nz in its place")
      ->required()
      ->expected(1, 6)
      ->type_name("FILE");
}

void add_map_input_options(CLI::App& app, bake::MapInput& input) {
  add_choice(app, "--layout", input.layout, bake::layout_names(),
             "Environment layout; auto uses the EXR envmap attribute, then the aspect ratio");
  add_choice(app, "--cube-convention", input.cube_convention,
             envmap::cube_conventions(),
             "Face orientation of strip-h, strip-v and faces: OpenEXR's, or OpenGL/Direct3D's");
  app.add_option("--subimage", input.read.subimage, "Subimage (EXR part) to read")
      ->transform(integer_in(0, std::numeric_limits<int>::max()))
      ->default_str("0");
  app.add_option("--layer", input.read.layer,
                 "EXR layer to read: a part name, or a channel prefix such as 'diffuse' for "
                 "diffuse.R, diffuse.G, diffuse.B");
  app.add_option("--max-pixels", input.read.max_pixels,
                 "Refuse images with more pixels than this, before reading them")
      ->transform(integer_in(1, std::numeric_limits<std::int64_t>::max()))
      ->default_str(std::to_string(input.read.max_pixels));
  add_choice(app, "--decoder", input.read.decoder,
             {{"auto", io::Decoder::automatic},
              {"oiio", io::Decoder::openimageio},
              {"native", io::Decoder::native}},
             "auto: OpenEXR and Radiance HDR natively, others through OpenImageIO; oiio: "
             "every file through OpenImageIO; native: never OpenImageIO");
  add_choice(app, "--nonfinite", input.texels.nonfinite, envmap::nonfinite_policies(),
             "NaN/Inf texels: refuse the map, replace by 0, or clamp to the float range");
  add_choice(app, "--negative", input.texels.negative, envmap::negative_policies(),
             "Negative texel values: keep (counted and reported) or clamp to 0");
  add_color_options(app, input.color);
}

void add_color_options(CLI::App& app, io::ColorOptions& color) {
  app.add_option("--input-colorspace", color.input_space,
                 "Colour space of the input (overrides the file's metadata, chromaticities and "
                 "format default); raw skips colour management");
  app.add_option("--working-colorspace", color.working_space,
                 "Linear colour space the coefficients are computed in")
      ->default_str(io::kDefaultWorkingSpace);
  app.add_option("--ocio-config", color.config_file,
                 "OpenColorIO config file (default: $OCIO, else the built-in config)")
      ->type_name("FILE");
  if (const char* env = std::getenv("OCIO")) color.config_env = env;
}

void add_quality_options(CLI::App& app, envmap::QualityOptions& quality) {
  quality.quality = envmap::kDefaultQuality;
  std::vector<RetiredChoice> retired;
  for (const char* name : {"draft", "balanced"}) {
    retired.push_back({name, std::string(envmap::removed_quality_hint(name)) +
                                 " (docs/performance.md#tradeoff); use --quality reference (what auto gives), "
                                 "or --max-resolution N for a coarser grid"});
  }
  add_choice(app, "--quality", quality.quality, envmap::qualities(),
             "Integration of the map: reference uses every texel for every degree; auto (the default) is "
             "the fastest setting never slower than reference, which is reference on every layout",
             retired);
  app.add_option("--max-resolution", quality.max_resolution,
                 "Integrate the degrees above " + std::to_string(envmap::kExactLmax) +
                     " on at most N rows (a 2N x N lat-long grid of flux-weighted centroids) when the "
                     "map has " + std::to_string(envmap::kMinReduction) + " texels per grid cell")
      ->transform(integer_in(1, 1 << 20))
      ->type_name("N");
}

void add_exec_options(CLI::App& app, Exec& exec) {
  app.add_option("-j,--threads", exec.threads,
                 "Worker threads (0 = all cores); results are identical for any value")
      ->transform(integer_in(0, kMaxThreads))
      ->default_str("0");
}

void add_rotation_option(CLI::App& app, std::vector<std::string>& specs, const std::string& help) {
  app.add_option("--rotation", specs, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("SPEC");
}

}  // namespace shbake::cli
