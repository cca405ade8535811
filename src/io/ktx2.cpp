// SPDX-License-Identifier: MIT
#include "io/ktx2.h"

#include <half.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "io/half_range.h"

namespace shbake::io {
namespace {

constexpr unsigned char kIdentifier[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32,
                                           0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr std::size_t kHeaderBytes = 12 + 9 * 4;       // identifier + header
constexpr std::size_t kIndexBytes = 4 * 4 + 2 * 8;     // DFD, KVD, SGD offsets and lengths
constexpr std::size_t kLevelIndexBytes = 3 * 8;        // one level
constexpr std::uint32_t kSamples = 4;
constexpr std::uint32_t kBasicBlockBytes = 24 + 16 * kSamples;
constexpr std::uint32_t kDfdBytes = 4 + kBasicBlockBytes;

// Khronos Data Format Specification 1.3, basic descriptor block.
constexpr std::uint32_t kModelRgbsda = 1;
constexpr std::uint32_t kPrimariesUnspecified = 0;
constexpr std::uint32_t kTransferLinear = 1;
constexpr std::uint32_t kDfdVersion = 2;
constexpr std::uint32_t kDatatypeFloatSigned = 0x80 | 0x40;
constexpr std::uint32_t kChannelIds[kSamples] = {0, 1, 2, 15};  // R, G, B, A

void put_u32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

void put_u64(std::string& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

std::uint32_t float_bits(float f) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

std::size_t padded4(std::size_t n) { return (n + 3) / 4 * 4; }

std::string dfd(std::uint32_t channel_bytes) {
  std::string out;
  put_u32(out, kDfdBytes);
  put_u32(out, 0);  // vendorId 0 (Khronos), descriptorType 0 (basic)
  put_u32(out, kDfdVersion | (kBasicBlockBytes << 16));
  put_u32(out, kModelRgbsda | (kPrimariesUnspecified << 8) | (kTransferLinear << 16));  // flags 0
  put_u32(out, 0);  // texel block 1x1x1x1
  put_u32(out, channel_bytes * kSamples);  // bytesPlane0; planes 1-3 zero
  put_u32(out, 0);                          // planes 4-7
  const std::uint32_t bits = 8 * channel_bytes;
  for (std::uint32_t s = 0; s < kSamples; ++s) {
    put_u32(out, (s * bits) | ((bits - 1) << 16) | ((kChannelIds[s] | kDatatypeFloatSigned) << 24));
    put_u32(out, 0);  // sample position
    put_u32(out, float_bits(-1.0f));
    put_u32(out, float_bits(1.0f));
  }
  return out;
}

std::string kvd(const Ktx2Array& t) {
  std::vector<std::pair<std::string, std::string>> entries{{"KTXorientation", "rd"},
                                                           {"KTXwriter", t.writer}};
  entries.insert(entries.end(), t.metadata.begin(), t.metadata.end());
  std::sort(entries.begin(), entries.end());
  std::string out;
  for (const auto& [key, value] : entries) {
    const std::size_t length = key.size() + 1 + value.size() + 1;
    put_u32(out, static_cast<std::uint32_t>(length));
    out += key;
    out.push_back('\0');
    out += value;
    out.push_back('\0');
    out.resize(padded4(out.size()), '\0');
  }
  return out;
}

void check(const std::string& path, const Ktx2Array& t) {
  const auto expected = static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height) *
                        static_cast<std::size_t>(t.layers) * 4;
  if (t.width < 1 || t.height < 1 || t.layers < 1 || t.texels.size() != expected) {
    throw Error(ErrorKind::internal, path + ": KTX2 texture size does not match its texels");
  }
  for (const auto& entry : t.metadata) {
    if (entry.first.empty() || entry.first.rfind("KTX", 0) == 0) {
      throw Error(ErrorKind::internal, path + ": KTX2 metadata key '" + entry.first + "' is reserved");
    }
  }
  for (std::size_t k = 0; k < t.texels.size(); ++k) {
    const float v = t.texels[k];
    if (!std::isfinite(v) || (t.texel == Ktx2Texel::rgba16f && !fits_half(v))) {
      throw Error(ErrorKind::limit, path + ": writing KTX2: texel value " + std::to_string(v) +
                                        " does not fit the " +
                                        (t.texel == Ktx2Texel::rgba16f ? "half" : "float") + " texel type");
    }
  }
}

}  // namespace

std::string encode_ktx2_array(const std::string& path, const Ktx2Array& t) {
  check(path, t);
  const bool half16 = t.texel == Ktx2Texel::rgba16f;
  const std::uint32_t channel_bytes = half16 ? 2 : 4;
  const std::string descriptor = dfd(channel_bytes);
  const std::string key_values = kvd(t);
  const std::size_t dfd_offset = kHeaderBytes + kIndexBytes + kLevelIndexBytes;
  const std::size_t kvd_offset = dfd_offset + descriptor.size();
  // The level starts at a multiple of lcm(texel size, 4) = the texel size (8 or 16).
  const std::size_t texel_bytes = channel_bytes * kSamples;
  const std::size_t level_offset = (kvd_offset + key_values.size() + texel_bytes - 1) / texel_bytes * texel_bytes;
  const std::size_t level_bytes = t.texels.size() * channel_bytes;

  std::string out(reinterpret_cast<const char*>(kIdentifier), sizeof kIdentifier);
  out.reserve(level_offset + level_bytes);
  put_u32(out, half16 ? kVkFormatR16G16B16A16Sfloat : kVkFormatR32G32B32A32Sfloat);
  put_u32(out, channel_bytes);  // typeSize
  put_u32(out, static_cast<std::uint32_t>(t.width));
  put_u32(out, static_cast<std::uint32_t>(t.height));
  put_u32(out, 0);  // pixelDepth
  put_u32(out, static_cast<std::uint32_t>(t.layers));
  put_u32(out, 1);  // faceCount
  put_u32(out, 1);  // levelCount
  put_u32(out, 0);  // supercompressionScheme
  put_u32(out, static_cast<std::uint32_t>(dfd_offset));
  put_u32(out, static_cast<std::uint32_t>(descriptor.size()));
  put_u32(out, static_cast<std::uint32_t>(kvd_offset));
  put_u32(out, static_cast<std::uint32_t>(key_values.size()));
  put_u64(out, 0);  // sgdByteOffset
  put_u64(out, 0);  // sgdByteLength
  put_u64(out, level_offset);
  put_u64(out, level_bytes);
  put_u64(out, level_bytes);  // uncompressedByteLength
  out += descriptor;
  out += key_values;
  out.resize(level_offset, '\0');
  for (const float v : t.texels) {
    if (half16) {
      const std::uint16_t bits = Imath::half(v).bits();
      out.push_back(static_cast<char>(bits & 0xffu));
      out.push_back(static_cast<char>(bits >> 8));
    } else {
      put_u32(out, float_bits(v));
    }
  }
  return out;
}

}  // namespace shbake::io
