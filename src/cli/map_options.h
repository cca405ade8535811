// SPDX-License-Identifier: MIT
// Option groups shared by the commands that read environment maps.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "bake/project_map.h"
#include "core/parallel.h"

namespace shbake::cli {

/// The INPUT argument: one image, or six face images (+X, -X, +Y, -Y, +Z, -Z) for the
/// faces layout, bound to input.path and input.face_paths.
CLI::Option* add_map_input_argument(CLI::App& app, bake::MapInput& input);

/// --layout, --cube-convention, --subimage, --layer, --max-pixels, --nonfinite,
/// --negative, bound to `input`.
void add_map_input_options(CLI::App& app, bake::MapInput& input);

/// --threads, bound to `exec`.
void add_exec_options(CLI::App& app, Exec& exec);

}  // namespace shbake::cli
