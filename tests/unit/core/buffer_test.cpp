// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "core/buffer.h"

namespace t_unit_core_buffer_test {

namespace {

// The "VmFlags" line of the mapping of /proc/self/smaps that contains address p, or "" if
// there is none (not Linux, or no such mapping).
std::string vm_flags_of(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= a && a < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

bool thp_configured() {
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  return std::getline(enabled, mode) && mode.find("[never]") == std::string::npos;
}

}  // namespace

TEST_CASE("a buffer of 2 MiB or more is aligned to 2 MiB and advised huge pages, a small one is not",
          "[core][buffer]") {
  // 3 MiB of floats plus one: not a multiple of the huge-page size, so the rounding is used.
  shbake::Buffer<float> big((std::size_t{3} << 20) / sizeof(float) + 1);
  REQUIRE(shbake::advises_huge_pages(big.size() * sizeof(float)) == shbake::advises_huge_pages(shbake::kHugePageBytes));
  for (std::size_t i = 0; i < big.size(); i += 4099) big[i] = static_cast<float>(i);
  big.back() = -1.0f;
  for (std::size_t i = 0; i < big.size() - 1; i += 4099) CHECK(big[i] == static_cast<float>(i));
  CHECK(big.back() == -1.0f);
  CHECK(big[1] == 0.0f);  // never written: value-initialised like std::vector

  shbake::Buffer<float> small(1000, 2.5f);
  CHECK_FALSE(shbake::advises_huge_pages(small.size() * sizeof(float)));
  CHECK(small[999] == 2.5f);

  if (!shbake::advises_huge_pages(shbake::kHugePageBytes)) {
    WARN("SKIPPED: this system has no MADV_HUGEPAGE; buffers use normal pages");
    return;
  }
  CHECK(reinterpret_cast<std::uintptr_t>(big.data()) % shbake::kHugePageBytes == 0);
  // The kernel's own record of the advice: the mapping's VmFlags carry "hg" (MADV_HUGEPAGE).
  const std::string flags = vm_flags_of(big.data());
  if (flags.empty() || !thp_configured()) {
    WARN("SKIPPED the VmFlags check: no /proc/self/smaps entry or transparent huge pages off");
    return;
  }
  INFO(flags);
  CHECK((flags + " ").find(" hg ") != std::string::npos);
  const std::string small_flags = vm_flags_of(small.data());
  INFO(small_flags);
  CHECK((small_flags + " ").find(" hg ") == std::string::npos);
}

TEST_CASE("buffers grow, copy and move like std::vector, aligned to a cache line at every size", "[core][buffer]") {
  shbake::Buffer<double> v;
  for (int i = 0; i < 400000; ++i) v.push_back(i * 0.5);  // crosses the 2 MiB threshold
  const shbake::Buffer<double> copy = v;
  shbake::Buffer<double> moved = std::move(v);
  REQUIRE(copy.size() == 400000);
  REQUIRE(moved.size() == 400000);
  for (int i = 0; i < 400000; i += 997) {
    CHECK(copy[static_cast<std::size_t>(i)] == i * 0.5);
    CHECK(moved[static_cast<std::size_t>(i)] == i * 0.5);
  }
  moved.resize(10);
  moved.shrink_to_fit();
  CHECK(moved.back() == 4.5);
  // Alignment at sizes around the operator new / huge-page boundary, and tiny ones.
  for (std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{1000}, shbake::kHugePageBytes / 8 - 1,
                        shbake::kHugePageBytes / 8, shbake::kHugePageBytes / 8 + 1}) {
    const shbake::Buffer<double> b(n, 1.0);
    INFO("doubles: " << n);
    CHECK(reinterpret_cast<std::uintptr_t>(b.data()) % shbake::kCacheLineBytes == 0);
    CHECK(b[n - 1] == 1.0);
  }
}

}  // namespace t_unit_core_buffer_test
