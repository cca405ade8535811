// SPDX-License-Identifier: MIT
// KTX 2.0 texture arrays of RGBA floating-point texels, encoded in memory (the Khronos
// KTX File Format Specification, version 2.0 [1]).
//
// What is written, for W x H texels and N array layers:
//  * the 12-byte identifier, then the header: vkFormat VK_FORMAT_R16G16B16A16_SFLOAT (97)
//    with typeSize 2, or VK_FORMAT_R32G32B32A32_SFLOAT (109) with typeSize 4;
//    pixelWidth W, pixelHeight H, pixelDepth 0, layerCount N (an array texture even when
//    N = 1), faceCount 1, levelCount 1 (no mipmaps), supercompressionScheme 0 (none);
//  * the index (DFD, KVD; no supercompression global data) and one level-index entry;
//  * the data format descriptor: one basic block, colour model RGBSDA, primaries
//    unspecified (the texels are coefficients, not colours), transfer linear, straight
//    alpha, 1x1x1x1 texel blocks, bytesPlane0 = 8 or 16, and four samples R, G, B, A at
//    bit offsets 0, b, 2b, 3b (b = 16 or 32), datatype float | signed, sampleLower -1.0f
//    and sampleUpper 1.0f (the values the specification gives for signed floats);
//  * key/value data, sorted by key, each entry padded to 4 bytes: KTXorientation "rd"
//    (the first row of each layer is the top of the image), KTXwriter, and the caller's
//    own keys (which must not start with "KTX");
//  * the level, aligned to the texel size: layer after layer, each H rows of W texels from
//    the top row down, each texel R, G, B, A little-endian.
// Half texels are rounded to nearest (ties to even) from float.
//
// [1] https://registry.khronos.org/KTX/specs/2.0/ktxspec.v2.html
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace shbake::io {

inline constexpr std::uint32_t kVkFormatR16G16B16A16Sfloat = 97;
inline constexpr std::uint32_t kVkFormatR32G32B32A32Sfloat = 109;

enum class Ktx2Texel { rgba16f, rgba32f };

struct Ktx2Array {
  int width = 0;
  int height = 0;
  int layers = 0;
  Ktx2Texel texel = Ktx2Texel::rgba32f;
  /// layers x height x width x 4 values: layer-major, rows from the top.
  std::span<const float> texels;
  std::string writer;  ///< the KTXwriter value, e.g. "shbake 0.1.0"
  /// Further key/value entries (string values, written NUL-terminated).
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// The file bytes. `path` (where they will be written) names the file in errors. Throws
/// Error(internal) when the sizes do not match the texels, a size is below 1, or a
/// metadata key is empty or starts with "KTX"; Error(limit) when a half texel overflows
/// (|v| >= 65520, which rounds to infinity; io/half_range.h) or a value is not finite.
std::string encode_ktx2_array(const std::string& path, const Ktx2Array& texture);

}  // namespace shbake::io
