// SPDX-License-Identifier: MIT
// The representation options of `shbake irradiance` (--representation, --representations,
// --max-irradiance-error): wiring to bake/representations.h, bake/representation_targets.h
// and io/representation_json.h.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "bake/project_map.h"
#include "cli/command.h"
#include "cli/target_outputs.h"
#include "core/axes.h"
#include "core/parallel.h"
#include "envmap/sun.h"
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
  /// -o, --target (native: the representation file; an engine: its format, for the lN
  /// forms it holds, bake/representation_targets.h), --shader, --native-output (the
  /// representation file beside engine files).
  TargetOutputArgs out;
  Axes axes;
  Exec exec;
  int lmax = 2;                 ///< the highest lN candidate (at least 2)
  envmap::SunOptions sun;       ///< for "+sun" candidates
  bool divide_by_pi = false;    ///< engine targets that honour it (directx)
  /// Options that do not apply to representations, by flag name; refused when given.
  std::vector<std::string> conflicting;
};

void run_representations(const RepresentationArgs& args, const RepresentationRun& run, const Diagnostics& diag);

}  // namespace shbake::cli
