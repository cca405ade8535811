// SPDX-License-Identifier: MIT
// How float R, G, B texels are laid out in a strip of rows of width W. Both layouts keep
// each row in one run of 3 W floats (row r starts at 3 W r), so a strip splits into rows
// the same way in either; they differ only within a row:
//   interleaved  value c of texel x at 3 x + c        (R G B R G B ...)
//   planar_rows  value c of texel x at c W + x        (R[W] G[W] B[W]: OpenEXR's scan line)
// The decoders write either (io::ImageReader::read_rgb_rows). Consumers that read one
// channel of many texels at a time (the row kernel, envmap/latlong_rows.h) take planar
// rows at full vector width; picking a channel out of interleaved texels costs them about
// a quarter of their time. Every other stage takes interleaved strips.
#pragma once

#include <cstddef>
#include <span>

namespace shbake {

enum class RgbLayout {
  interleaved,  ///< R, G, B per texel
  planar_rows,  ///< per row: W values of R, then of G, then of B
};

/// The offset, within its row, of value c (0, 1, 2) of texel x in a row of `width` texels.
constexpr std::size_t rgb_offset(RgbLayout layout, std::size_t width, std::size_t x,
                                 std::size_t c) noexcept {
  return layout == RgbLayout::interleaved ? 3 * x + c : c * width + x;
}

/// The texel (within its row) that holds the value at offset i of a row of `width`.
constexpr std::size_t rgb_texel(RgbLayout layout, std::size_t width, std::size_t i) noexcept {
  return layout == RgbLayout::interleaved ? i / 3 : i % width;
}

/// "interleaved" or "planar-rows".
constexpr const char* rgb_layout_name(RgbLayout layout) noexcept {
  return layout == RgbLayout::interleaved ? "interleaved" : "planar-rows";
}

/// Rows [y0, y0 + rows) of a float R, G, B image, each row 3 W floats in `layout` (W the
/// width of the image the consumer integrates): what every stage of a projection takes.
struct Strip {
  int y0 = 0;
  int rows = 0;
  std::span<const float> rgb;  ///< 3 W rows floats
  RgbLayout layout = RgbLayout::interleaved;
};

}  // namespace shbake
