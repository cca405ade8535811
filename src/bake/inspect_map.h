// SPDX-License-Identifier: MIT
// What `shbake info` reports about an environment map: the file's header, the layout that
// would be chosen and why, what is known of its colour space, per-channel statistics, bad
// texel counts and the solid-angle-weighted mean radiance. Streams the image in strips like
// project_map, so it needs no more memory than a projection.
#pragma once

#include "bake/project_map.h"
#include "io/info_report.h"

namespace shbake::bake {

using MapInfo = io::InfoDocument;

/// Reads `input` (the same inputs and options as project_map) and reports on it. A layout
/// that cannot be told is reported in layout.error, not thrown; every other failure
/// throws shbake::Error as project_map does. `cancel` is checked before each strip.
MapInfo inspect_map(const MapInput& input, const CancelToken& cancel = {});

}  // namespace shbake::bake
