// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "core/buffer.h"
#include "core/error.h"
#include "sh/coeffs.h"

namespace t_unit_sh_coeffs_test {

using namespace shbake;
using namespace shbake::sh;

bool all_zero(const ShCoeffs& c) {
  for (const double v : c.data()) {
    if (v != 0.0 || std::signbit(v)) return false;
  }
  return true;
}

TEST_CASE("ShCoeffs(lmax, channels) is all +0 even in storage that held other values", "[sh][coeffs]") {
  // Storage is reused by the allocator for same-sized requests; every earlier object is
  // filled with NaN first, so a constructor that skipped its zeroing would show it.
  for (const int lmax : {0, 2, 40, 700}) {
    for (int round = 0; round < 4; ++round) {
      {
        ShCoeffs dirty(lmax, 3, unwritten);
        for (double& v : dirty.data()) v = std::numeric_limits<double>::quiet_NaN();
      }
      const ShCoeffs c(lmax, 3);
      INFO("lmax " << lmax << ", round " << round);
      CHECK(all_zero(c));
    }
  }
}

TEST_CASE("ShCoeffs's two constructors give the same size and a cache-line aligned array", "[sh][coeffs]") {
  for (const int lmax : {0, 1, 8, 300}) {
    for (const int channels : {1, 3, 5}) {
      const ShCoeffs zero(lmax, channels);
      const ShCoeffs raw(lmax, channels, unwritten);
      CHECK(raw.lmax() == lmax);
      CHECK(raw.channels() == channels);
      CHECK(raw.size() == (lmax + 1) * (lmax + 1));
      CHECK(raw.data().size() == zero.data().size());
      CHECK(zero.data().size() == static_cast<std::size_t>((lmax + 1) * (lmax + 1) * channels));
      CHECK(reinterpret_cast<std::uintptr_t>(raw.data().data()) % kCacheLineBytes == 0);
      CHECK(reinterpret_cast<std::uintptr_t>(zero.data().data()) % kCacheLineBytes == 0);
    }
  }
}

TEST_CASE("ShCoeffs copies hold the same values, and both constructors refuse a bad size", "[sh][coeffs]") {
  ShCoeffs a(3, 2, unwritten);
  for (std::size_t i = 0; i < a.data().size(); ++i) a.data()[i] = static_cast<double>(i) + 0.5;
  const ShCoeffs b = a;
  CHECK(b == a);
  CHECK(b.data().data() != a.data().data());
  for (const auto& [lmax, channels] : std::vector<std::pair<int, int>>{{-1, 1}, {kMaxLmax + 1, 1}, {2, 0}}) {
    CHECK_THROWS_AS(ShCoeffs(lmax, channels), Error);
    CHECK_THROWS_AS(ShCoeffs(lmax, channels, unwritten), Error);
  }
}

}  // namespace t_unit_sh_coeffs_test
