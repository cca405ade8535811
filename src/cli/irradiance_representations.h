// SPDX-License-Identifier: MIT
// The representation options of `shbake irradiance` (--representation, --representations,
// --max-irradiance-error): wiring to bake/representations.h and io/representation_json.h.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "bake/project_map.h"
#include "cli/command.h"
#include "core/axes.h"
#include "core/parallel.h"
#include "envmap/sun.h"
#include "io/shader_text.h"
#include "sh/representation_error.h"

namespace shbake::cli {

struct RepresentationArgs {
  std::string name;               ///< --representation
  bool table = false;             ///< --representations
  std::optional<double> budget;   ///< --max-irradiance-error
  sh::ErrorMetric metric = sh::kDefaultErrorMetric;  ///< --error-metric
};

void add_representation_options(CLI::App& app, RepresentationArgs& args);

/// True when one of the options above was given (the run then goes to run_representations).
bool representation_mode(const RepresentationArgs& args) noexcept;

/// What the representation run takes from the rest of the command line.
struct RepresentationRun {
  bake::MapInput input;
  std::string output;
  Axes axes;
  Exec exec;
  int lmax = 2;                 ///< the highest lN candidate (at least 2)
  envmap::SunOptions sun;       ///< for "+sun" candidates
  std::optional<io::ShaderLanguage> shader;
  std::string shader_output;    ///< empty: next to the output
  /// Options that do not apply to representations, by flag name; refused when given.
  std::vector<std::string> conflicting;
};

void run_representations(const RepresentationArgs& args, const RepresentationRun& run, const Diagnostics& diag);

}  // namespace shbake::cli
