// SPDX-License-Identifier: MIT
// Engine-target files (formats/irradiance-targets.schema.json and formats/targets.md): the
// numbers of targets::convert in the layout each engine loads, with shbake's provenance in a
// place that engine's loader ignores (three: object.userData.shbake; glTF: the light's
// extras.shbake; the other JSON targets: a top-level "shbake" object), and the extracted
// lights in each engine's own light form (io/target_lights.h). glTF is a complete document.
// Filament is written as cmgen's sh.txt, nine lines "(r, g, b); // L00, irradiance,
// pre-scaled base" and four lines per light, which carry no provenance (use
// --native-output for that).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "io/irradiance_json.h"
#include "io/representation_json.h"
#include "targets/targets.h"

namespace shbake::io {

inline constexpr const char* kTargetFormat = "shbake.irradiance-target";
inline constexpr int kTargetSchemaVersion = 1;

/// The representation an engine file holds (shbake irradiance --representation or
/// --max-irradiance-error), recorded in the provenance as "representation": its name,
/// floats, measured error and, with a budget, the choice (io/representation_json.h).
struct TargetRepresentation {
  const RepresentationsReport* report = nullptr;  ///< none: a plain irradiance bake
  std::size_t index = 0;                          ///< the row written
  std::optional<double> budget;
  sh::ErrorMetric metric = sh::kDefaultErrorMetric;
};

/// The file for data.target (any target except native). `doc` is the native irradiance
/// document the data was derived from (for the colour-space, source, window and tool
/// records); `name` labels the light or probe (the source's file stem).
std::string format_target(const targets::EngineData& data, const IrradianceDocument& doc,
                          const std::string& name, const TargetRepresentation& representation = {});

}  // namespace shbake::io
