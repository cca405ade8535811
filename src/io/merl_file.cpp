// SPDX-License-Identifier: MIT
#include "io/merl_file.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/files.h"

namespace shbake::io {
namespace {

constexpr std::size_t kHeaderBytes = 12;
constexpr std::int64_t kMaxSamples = std::int64_t{1} << 27;

std::uint64_t little_endian(const unsigned char* p, int bytes) noexcept {
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw Error(ErrorKind::invalid_input, path + ": reading MERL BRDF: " + what);
}

}  // namespace

brdf::MerlTable read_merl(const std::string& path) {
  const std::string bytes = read_text_file(path);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < kHeaderBytes) {
    bad(path, "file of " + std::to_string(bytes.size()) +
                  " bytes is too short for the 12-byte header (three int32 dimensions)");
  }
  std::int32_t dims[3];
  for (int k = 0; k < 3; ++k) {
    const auto u = static_cast<std::uint32_t>(little_endian(data + 4 * k, 4));
    std::memcpy(&dims[k], &u, sizeof u);
  }
  for (int k = 0; k < 3; ++k) {
    if (dims[k] < 1 || dims[k] > 4096) {
      bad(path, "dimensions " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                    " x " + std::to_string(dims[2]) + " are not a MERL table (expected e.g. 90 x 90 x 180)");
    }
  }
  const std::int64_t n = std::int64_t{dims[0]} * dims[1] * dims[2];
  if (n > kMaxSamples) bad(path, "table of " + std::to_string(n) + " samples per channel is too large");
  const auto expected = kHeaderBytes + static_cast<std::size_t>(3 * n) * 8;
  if (bytes.size() != expected) {
    bad(path, std::string(bytes.size() < expected ? "truncated" : "trailing data") + ": " +
                  std::to_string(bytes.size()) + " bytes, expected " + std::to_string(expected) +
                  " for " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                  std::to_string(dims[2]) + " x 3 doubles");
  }
  std::vector<double> planar(static_cast<std::size_t>(3 * n));
  for (std::size_t k = 0; k < planar.size(); ++k) {
    const std::uint64_t u = little_endian(data + kHeaderBytes + 8 * k, 8);
    double v;
    std::memcpy(&v, &u, sizeof v);
    if (!std::isfinite(v)) {
      bad(path, "value " + std::to_string(k) + " is not finite");
    }
    planar[k] = v;
  }
  brdf::MerlTable t = brdf::merl_table_from_planar(dims[0], dims[1], dims[2], planar);
  return t;
}

}  // namespace shbake::io
