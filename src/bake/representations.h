// SPDX-License-Identifier: MIT
// Every irradiance representation of a map (sh/representation.h) with its measured error
// against the map's own irradiance, and the cheapest one that meets an error budget
// (docs/numerics.md#representation-error).
//
// One read of the map projects it (at the highest degree any candidate needs, at least 2)
// and bins its texels into the brute-force reference of envmap/irradiance_reference.h, in the
// frame `axes` gives (bake/verify.h read_map_in_frame). The reference irradiance E_ref is
// evaluated at the samples of sh/sphere_samples.h. With "+sun" candidates the map is read
// twice more (bake/irradiance.h, sun extraction): the residual's coefficients and the
// lights give those candidates, and the ambient cube of the residual is fitted to E_ref
// minus the lights. Every candidate is measured against the same E_ref (sh/representation_
// error.h), so the figures compare.
//
// Choice: among the candidates whose error (the worst channel's value of the metric, by
// default max_over_peak, sh::kDefaultErrorMetric) is <= the budget, the fewest stored floats; ties go to the smaller
// error, then to the earlier candidate.
//
// Determinism: the map is read, binned and projected as bake/verify.h does; fits and
// errors are deterministic (sh/), so the report is identical for any thread count.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bake/project_map.h"
#include "core/axes.h"
#include "core/parallel.h"
#include "envmap/sun.h"
#include "io/representation_json.h"

namespace shbake::bake {

struct RepresentationsOptions {
  Axes axes;                       ///< frame of the coefficients (as --axes of a projection)
  Exec exec;
  int sample_rows = 64;            ///< sh::sphere_samples rows (8192 normals)
  int max_level = 9;               ///< finest brute-force cell grid, 2^(k+1) x 2^k
  envmap::SunOptions sun;          ///< detection settings of the "+sun" candidates
  double relative_floor = 1e-3;    ///< of sh::measure_error (as verify's kRelativeFloor)
};

/// Measures every candidate. "+sun" candidates are left out, with a note, when the map has
/// no compact source. Throws the errors of reading the map, Error(invalid_argument) for an
/// empty candidate list or bad options.
io::RepresentationsReport measure_representations(const MapInput& input, const std::vector<sh::RepresentationSpec>& candidates,
                                              const RepresentationsOptions& options);

struct RepresentationChoice {
  std::size_t index = 0;  ///< into report.rows
  bool met = false;       ///< false: no candidate meets the budget; index is the best one
};

/// The choice above. Precondition: report.rows is not empty.
RepresentationChoice choose_representation(const io::RepresentationsReport& report, double budget,
                                           sh::ErrorMetric metric = sh::kDefaultErrorMetric) noexcept;

/// choose_representation, or Error(limit) naming the budget, the best error reached and
/// its representation when none meets it. Throws Error(invalid_argument) for a budget that
/// is not positive and finite.
std::size_t require_budget(const io::RepresentationsReport& report, double budget,
                           sh::ErrorMetric metric = sh::kDefaultErrorMetric);

}  // namespace shbake::bake
