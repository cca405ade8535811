// SPDX-License-Identifier: MIT
// io::encode_ktx2_array against the KTX 2.0 specification's byte layout, read here field by
// field (the independent parser ktx-parse reads whole files in tests/cli/brdf_cli_test.cpp),
// and its refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <span>
#include <vector>

#include "brdf/sh_texture.h"
#include "core/error.h"
#include "io/brdf_layers.h"
#include "io/brdf_texture.h"
#include "io/ktx2.h"

namespace t_unit_io_ktx2_test {

using shbake::Error;
using shbake::ErrorKind;
using namespace shbake::io;

namespace {

std::uint64_t le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(k)));
  return v;
}

ErrorKind kind_of(const Ktx2Array& t) {
  try {
    encode_ktx2_array("t.ktx2", t);
  } catch (const Error& e) {
    return e.kind();
  }
  FAIL("no error");
  return ErrorKind::internal;
}

}  // namespace

TEST_CASE("KTX2 arrays: identifier, header, index, DFD, key/value data and level as the specification lays out",
          "[io][ktx2]") {
  // 3 x 2 texels, 2 layers, half: the first texel of layer 1 holds 1, -2, 0.5, 65504.
  std::vector<float> texels(3 * 2 * 2 * 4, 0.25f);
  const float first[4] = {1.0f, -2.0f, 0.5f, 65504.0f};
  std::memcpy(&texels[3 * 2 * 4], first, sizeof first);
  Ktx2Array t;
  t.width = 3;
  t.height = 2;
  t.layers = 2;
  t.texel = Ktx2Texel::rgba16f;
  t.texels = texels;
  t.writer = "shbake test";
  t.metadata = {{"shbake:sidecar", "a.json"}};
  const std::string b = encode_ktx2_array("t.ktx2", t);
  const unsigned char id[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
  CHECK(std::memcmp(b.data(), id, 12) == 0);
  CHECK(le(b, 12, 4) == 97);  // VK_FORMAT_R16G16B16A16_SFLOAT
  CHECK(le(b, 16, 4) == 2);   // typeSize
  CHECK(le(b, 20, 4) == 3);
  CHECK(le(b, 24, 4) == 2);
  CHECK(le(b, 28, 4) == 0);  // pixelDepth
  CHECK(le(b, 32, 4) == 2);  // layerCount
  CHECK(le(b, 36, 4) == 1);  // faceCount
  CHECK(le(b, 40, 4) == 1);  // levelCount
  CHECK(le(b, 44, 4) == 0);  // supercompression
  const auto dfd_offset = le(b, 48, 4), dfd_length = le(b, 52, 4), kvd_offset = le(b, 56, 4), kvd_length = le(b, 60, 4);
  CHECK(dfd_offset == 104);  // right after the one-entry level index
  CHECK(dfd_length == 4 + 24 + 4 * 16);
  CHECK(kvd_offset == dfd_offset + dfd_length);
  CHECK(le(b, 64, 8) == 0);  // no supercompression global data
  CHECK(le(b, 72, 8) == 0);
  const auto level_offset = le(b, 80, 8), level_length = le(b, 88, 8);
  CHECK(level_offset % 8 == 0);  // lcm(texel size 8, 4)
  CHECK(level_offset >= kvd_offset + kvd_length);
  CHECK(level_length == 3 * 2 * 2 * 8);
  CHECK(le(b, 96, 8) == level_length);
  CHECK(b.size() == level_offset + level_length);
  // DFD: total size, basic block header, then the R sample.
  CHECK(le(b, dfd_offset, 4) == dfd_length);
  CHECK(le(b, dfd_offset + 4, 4) == 0);                          // Khronos, basic
  CHECK(le(b, dfd_offset + 8, 4) == (2u | (88u << 16)));         // version 2, block size 88
  CHECK(le(b, dfd_offset + 12, 4) == (1u | (0u << 8) | (1u << 16)));  // RGBSDA, unspecified, linear
  CHECK(le(b, dfd_offset + 20, 4) == 8);                          // bytesPlane0
  CHECK(le(b, dfd_offset + 28, 4) == (0u | (15u << 16) | (0xC0u << 24)));  // R: bits 0..15, float signed
  CHECK(le(b, dfd_offset + 28 + 48, 4) == (48u | (15u << 16) | ((15u | 0xC0u) << 24)));  // A: id 15
  // Key/value data sorted by key, each entry padded to 4 bytes.
  const std::string kv = b.substr(kvd_offset, kvd_length);
  const auto orient = kv.find("KTXorientation");
  const auto writer = kv.find("KTXwriter");
  const auto own = kv.find("shbake:sidecar");
  REQUIRE(orient != std::string::npos);
  CHECK(orient < writer);
  CHECK(writer < own);
  CHECK(kv.compare(orient, 18, std::string("KTXorientation\0rd\0", 18)) == 0);
  CHECK(le(kv, orient - 4, 4) == 18);
  CHECK(kvd_length % 4 == 0);
  // Layer 1's first texel (layers one after the other, rows from the top).
  const std::size_t at = level_offset + 3 * 2 * 8;
  CHECK(le(b, at, 2) == 0x3C00);      // 1.0
  CHECK(le(b, at + 2, 2) == 0xC000);  // -2.0
  CHECK(le(b, at + 4, 2) == 0x3800);  // 0.5
  CHECK(le(b, at + 6, 2) == 0x7BFF);  // 65504, the largest half
}

TEST_CASE("KTX2 arrays: float texels are stored bit for bit, and bad input is refused", "[io][ktx2]") {
  std::vector<float> texels{0.1f, -3e38f, 1e-40f, 7.0f};
  Ktx2Array t;
  t.width = t.height = t.layers = 1;
  t.texels = texels;
  const std::string b = encode_ktx2_array("t.ktx2", t);
  CHECK(le(b, 12, 4) == 109);
  const auto level = le(b, 80, 8);
  CHECK(level % 16 == 0);
  for (std::size_t k = 0; k < 4; ++k) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &texels[k], 4);
    CHECK(le(b, level + 4 * k, 4) == bits);
  }
  Ktx2Array over = t;
  std::vector<float> big{1.0f, 1.0f, 65520.0f, 1.0f};  // rounds to infinity in half
  over.texels = big;
  over.texel = Ktx2Texel::rgba16f;
  CHECK(kind_of(over) == ErrorKind::limit);
  Ktx2Array key = t;
  key.metadata = {{"KTXmine", "x"}};
  CHECK(kind_of(key) == ErrorKind::internal);
  Ktx2Array size = t;
  size.width = 2;
  CHECK(kind_of(size) == ErrorKind::internal);
}

TEST_CASE("KTX2 and OpenEXR layer texels: the half range ends where rounding reaches infinity, at 65520",
          "[io][ktx2][half]") {
  // Round to nearest even: 65504 is the largest half and the next would be 65536, so every
  // float below their midpoint 65520 rounds to 65504 (bits 0x7BFF) and 65520 itself to
  // infinity. The largest float below 65520 is 65520 - 2^-8.
  const float below = std::nextafter(65520.0f, 0.0f);
  REQUIRE(below == 65520.0f - 0.00390625f);
  Ktx2Array t;
  t.width = t.height = t.layers = 1;
  t.texel = Ktx2Texel::rgba16f;
  const std::vector<float> near{below, -below, 65504.5f, 1.0f};
  t.texels = near;
  const std::string b = encode_ktx2_array("t.ktx2", t);
  const auto level = le(b, 80, 8);
  CHECK(le(b, level, 2) == 0x7BFF);
  CHECK(le(b, level + 2, 2) == 0xFBFF);  // -65504
  CHECK(le(b, level + 4, 2) == 0x7BFF);
  const std::vector<float> at{1.0f, -65520.0f, 1.0f, 1.0f};
  t.texels = at;
  CHECK(kind_of(t) == ErrorKind::limit);

  // The OpenEXR parts' texels go through the same test (io::layer_texels).
  shbake::brdf::LobeTable table;
  table.lmax = 0;
  const auto layers = brdf_texture_layers(TextureForm::paraboloid, 0, 1);
  const auto one = std::span<const BrdfLayer>(layers);
  table.count = 1;
  table.coeffs = {static_cast<double>(below)};
  CHECK(layer_texels(table, one, PixelType::half, "t.exr")[0] == below);
  table.coeffs = {65520.0};
  try {
    layer_texels(table, one, PixelType::half, "t.exr");
    FAIL("65520 accepted as half");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::limit);
  }
  CHECK(layer_texels(table, one, PixelType::float32, "t.exr")[0] == 65520.0f);
}

}  // namespace t_unit_io_ktx2_test
