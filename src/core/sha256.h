// SPDX-License-Identifier: MIT
// SHA-256 (FIPS 180-4), used to record the identity of every input in output files.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace shbake {

class Sha256 {
 public:
  Sha256() noexcept;
  void update(std::span<const std::byte> data) noexcept;
  void update(std::string_view text) noexcept;
  /// Finishes the hash and returns the digest as 64 lower-case hex digits. The object must
  /// not be updated afterwards.
  std::string hex_digest() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace shbake
