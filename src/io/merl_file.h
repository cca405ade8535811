// SPDX-License-Identifier: MIT
// Reading MERL binary BRDF files (brdf/merl.h for the table layout).
//
// File format (little-endian, as written by the MERL database on x86): three int32
// dimensions n_h, n_d, n_p (90, 90, 180 in the database), then 3 n_h n_d n_p float64 values:
// every R, then every G, then every B, each channel indexed ip + n_p (id + n_d ih). Other
// dimensions are accepted (same index formulas at that resolution); the file size must
// match them exactly.
#pragma once

#include <string>

#include "brdf/merl.h"

namespace shbake::io {

/// Reads `path`. Throws Error(io) if it cannot be read, Error(invalid_input) naming the file
/// if the header is not three positive dimensions (each at most 4096, at most 2^27 samples)
/// or the size does not match them (truncated or trailing data), or a value is not finite.
brdf::MerlTable read_merl(const std::string& path);

}  // namespace shbake::io
