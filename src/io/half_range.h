// SPDX-License-Identifier: MIT
// Whether a float survives conversion to an IEEE 754 binary16 ("half") texel.
//
// Conversion rounds to nearest, ties to even (Imath::half, what OpenEXR and the KTX2
// encoder use): every finite |v| < 65520 becomes a finite half (65504 at most), and from
// 65520 on the value rounds to infinity. So the test is on the rounded result, not on
// |v| <= 65504.
#pragma once

#include <cmath>

#include <half.h>

namespace shbake::io {

/// True when v is finite and converts to a finite half.
inline bool fits_half(float v) noexcept {
  return std::isfinite(v) && std::isfinite(static_cast<float>(Imath::half(v)));
}

}  // namespace shbake::io
