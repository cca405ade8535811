// SPDX-License-Identifier: MIT
#include "cli/map_options.h"

#include <cstdlib>
#include <utility>
#include <vector>

#include "cli/choice.h"

namespace shbake::cli {

void add_map_input_options(CLI::App& app, bake::MapInput& input) {
  add_choice(app, "--layout", input.layout,
             {{"auto", bake::LayoutChoice::automatic}, {"latlong", bake::LayoutChoice::latlong}},
             "Environment layout; auto uses the EXR envmap attribute, then the aspect ratio");
  app.add_option("--subimage", input.read.subimage, "Subimage (EXR part) to read")
      ->check(CLI::NonNegativeNumber)
      ->default_str("0");
  app.add_option("--max-pixels", input.read.max_pixels,
                 "Refuse images with more pixels than this, before reading them")
      ->check(CLI::PositiveNumber)
      ->default_str(std::to_string(input.read.max_pixels));
  add_choice(app, "--nonfinite", input.texels.nonfinite,
             {{"error", envmap::NonFinitePolicy::error},
              {"zero", envmap::NonFinitePolicy::zero},
              {"clamp", envmap::NonFinitePolicy::clamp}},
             "NaN/Inf texels: refuse the map, replace by 0, or clamp to the float range");
  add_choice(app, "--negative", input.texels.negative,
             {{"keep", envmap::NegativePolicy::keep}, {"clamp", envmap::NegativePolicy::clamp}},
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
                 "OpenColorIO config file (default: $OCIO, else the built-in config)");
  if (const char* env = std::getenv("OCIO")) color.config_env = env;
}

void add_exec_options(CLI::App& app, Exec& exec) {
  app.add_option("-j,--threads", exec.threads,
                 "Worker threads (0 = all cores); results are identical for any value")
      ->check(CLI::NonNegativeNumber)
      ->default_str("0");
}

void add_rotation_option(CLI::App& app, std::vector<std::string>& specs, const std::string& help) {
  app.add_option("--rotation", specs, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("SPEC");
}

}  // namespace shbake::cli
