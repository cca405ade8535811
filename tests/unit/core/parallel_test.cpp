// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/parallel.h"

namespace t_unit_core_parallel_test {

TEST_CASE("parallel_for visits every index exactly once", "[core][parallel]") {
  for (int threads : {1, 2, 5, 0}) {
    std::vector<std::atomic<int>> hits(1000);
    shbake::parallel_for(shbake::Exec{threads}, hits.size(), [&](std::size_t i) { ++hits[i]; });
    for (const auto& h : hits) CHECK(h.load() == 1);
  }
  shbake::parallel_for(shbake::Exec{4}, 0, [](std::size_t) { FAIL("called for an empty range"); });
  CHECK(shbake::resolve_threads(shbake::Exec{3}) == 3);
  CHECK(shbake::resolve_threads(shbake::Exec{0}) >= 1);
}

TEST_CASE("parallel_for rethrows the exception of the lowest failing index", "[core][parallel]") {
  for (int threads : {1, 4}) {
    try {
      shbake::parallel_for(shbake::Exec{threads}, 100, [](std::size_t i) {
        if (i == 7 || i == 50) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      // With one thread index 7 fails first and stops the loop; with more threads 50 may
      // also throw, but 7 is reported.
      CHECK(std::string(e.what()) == "index 7");
    }
  }
}

}  // namespace t_unit_core_parallel_test
