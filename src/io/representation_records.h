// SPDX-License-Identifier: MIT
// The representation records other io writers embed (internal to src/io): an engine file
// made from a representation carries them in its provenance (io/target_json.h).
#pragma once

#include <cstddef>
#include <optional>

#include "io/json_text.h"
#include "io/representation_json.h"

namespace shbake::io {

/// {name, floats, error, choice}: row `index` of `report` as the representation file
/// records it ("error" and, with a budget, "choice" have the same keys and values there).
Json representation_summary_json(const RepresentationsReport& report, std::size_t index,
                                 std::optional<double> budget, sh::ErrorMetric metric);

}  // namespace shbake::io
