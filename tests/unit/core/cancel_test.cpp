// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <cstring>
#include <vector>

#include "core/cancel.h"
#include "core/parallel.h"

TEST_CASE("a cancel token reads its owner's flag, and check throws Cancelled with the signal",
          "[core][cancel]") {
  const shbake::CancelToken never;
  CHECK_FALSE(never.cancelled());
  CHECK_NOTHROW(never.check());
  std::atomic<int> flag{0};
  const shbake::CancelToken token(flag);
  CHECK_FALSE(token.cancelled());
  flag = SIGTERM;
  CHECK(token.signal() == SIGTERM);
  try {
    token.check();
    FAIL("check did not throw");
  } catch (const shbake::Cancelled& e) {
    CHECK(e.signal() == SIGTERM);
    CHECK(std::strcmp(e.what(), "terminated by SIGTERM") == 0);
  }
  CHECK(std::strcmp(shbake::Cancelled(SIGINT).what(), "interrupted by SIGINT") == 0);
  CHECK(std::strcmp(shbake::Cancelled(SIGHUP).what(), "stopped by signal 1") == 0);
}

TEST_CASE("parallel_for stops handing out indices once its token is set", "[core][cancel]") {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> flag{0};
    std::vector<std::atomic<int>> ran(1000);
    const shbake::Exec exec{threads, shbake::CancelToken(flag)};
    // Index 10 asks to stop: no index handed out after that runs. Threads may already be
    // inside indices handed out before, at most one per thread.
    CHECK_THROWS_AS(shbake::parallel_for(exec, ran.size(),
                                         [&](std::size_t i) {
                                           ran[i] = 1;
                                           if (i == 10) flag = SIGINT;
                                         }),
                    shbake::Cancelled);
    int count = 0;
    for (const auto& r : ran) count += r.load();
    INFO(threads << " threads: " << count << " indices ran");
    CHECK(count >= 11 - threads);
    CHECK(count <= 10 + threads);
  }
}
