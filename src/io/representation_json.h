// SPDX-License-Identifier: MIT
// The irradiance representation file (formats/irradiance-representation.schema.json) and
// the comparison report of every representation (formats/irradiance-representations.
// schema.json, plus a short text table); bake/representations.h measures them.
//
// Output is deterministic: keys in a fixed order, shortest round-trip numbers, no
// timestamps and no absolute paths.
#pragma once

#include <optional>
#include <string>

#include "io/coeff_json.h"
#include "io/irradiance_json.h"
#include "sh/representation.h"
#include "sh/representation_error.h"

namespace shbake::io {

struct MeasuredRepresentation {
  sh::IrradianceRepresentation representation;
  sh::RepresentationError error;
  std::string name;
};

struct RepresentationsReport {
  std::vector<MeasuredRepresentation> rows;  ///< in the order of the candidates
  CoeffDocument map;                         ///< the map's projection (records for outputs)
  std::vector<std::string> warnings;         ///< of reading the map, for the user
  std::vector<LightRecord> lights;       ///< the sources the "+sun" candidates carry
  std::optional<SunExtractionRecord> sun_extraction;  ///< how they were found (with "+sun")
  int sample_rows = 0;
  std::size_t normals = 0;
  double relative_floor = 0.0;
  double reference_bound = 0.0;   ///< largest relative error bound of the reference
  int reference_columns = 0, reference_rows = 0;
  std::vector<std::string> notes;  ///< e.g. "+sun" candidates left out (no source found)
};


inline constexpr const char* kRepresentationFormat = "shbake.irradiance-representation";
inline constexpr const char* kRepresentationsFormat = "shbake.irradiance-representations";
inline constexpr int kRepresentationSchemaVersion = 1;

/// The measured row `index` of `report` as a representation file; with `budget`, the
/// choice record (the budget and every candidate's error) is included.
std::string format_representation_json(const RepresentationsReport& report, std::size_t index,
                                       std::optional<double> budget = {},
                                       sh::ErrorMetric metric = sh::kDefaultErrorMetric);

/// Every row of `report` (the comparison table) as JSON.
std::string format_representations_json(const RepresentationsReport& report);

/// The same as a short text table: name, floats a channel, worst max and RMS relative
/// error, lowest minimum; one line a representation (the notes are in the JSON only).
std::string format_representations_text(const RepresentationsReport& report);

}  // namespace shbake::io
