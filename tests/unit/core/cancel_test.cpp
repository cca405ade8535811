// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>
#include <cstring>
#include <vector>

#include "core/cancel.h"
#include "core/parallel.h"

namespace t_unit_core_cancel_test {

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
  CHECK(std::strcmp(shbake::Cancelled(SIGHUP).what(), "hung up by SIGHUP") == 0);
  CHECK(std::strcmp(shbake::Cancelled(SIGPIPE).what(), "stopped by SIGPIPE") == 0);
  CHECK(std::strcmp(shbake::Cancelled(SIGUSR1).what(), "stopped by signal 10") == 0);
  const shbake::Cancelled reason(SIGPIPE, "<stdout>: writing: the reader closed the pipe (SIGPIPE)");
  CHECK(reason.signal() == SIGPIPE);
  CHECK(std::strcmp(reason.what(), "<stdout>: writing: the reader closed the pipe (SIGPIPE)") == 0);
}

TEST_CASE("a CancelPoll reads the flag once per kCancelPollWork units of work", "[core][cancel]") {
  std::atomic<int> flag{SIGTERM};
  const shbake::CancelToken token(flag);
  // Steps of 1000 units: the flag is read at step kCancelPollWork / 1000 (262), not before.
  const std::size_t interval = shbake::kCancelPollWork / 1000;
  shbake::CancelPoll poll(token, 1000);
  for (std::size_t k = 1; k < interval; ++k) REQUIRE_NOTHROW(poll.step());
  CHECK_THROWS_AS(poll.step(), shbake::Cancelled);
  // A step of at least kCancelPollWork units (a texel at a high lmax) reads it every time;
  // a step given as 0 units counts as 1: read every kCancelPollWork steps.
  shbake::CancelPoll big(token, shbake::kCancelPollWork * 4);
  CHECK(big.stopped());
  CHECK(big.stopped());
  shbake::CancelPoll tiny(token, 0);
  std::size_t steps = 1;
  while (!tiny.stopped()) ++steps;
  CHECK(steps == shbake::kCancelPollWork);
  // Not cancelled: never throws, never stops.
  const shbake::CancelToken never;
  shbake::CancelPoll quiet(never, 1);
  for (std::size_t k = 0; k < 3 * shbake::kCancelPollWork; ++k) REQUIRE_FALSE(quiet.stopped());
}

TEST_CASE("parallel_for stops handing out indices once its token is set", "[core][cancel]") {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> flag{0};
    // Far more indices than can run before index 10's body, however the threads are
    // scheduled, so that the run is always cut short.
    std::vector<std::atomic<int>> ran(100000);
    std::atomic<int> late{0};  // bodies that found the flag already set on entry
    const shbake::Exec exec{threads, shbake::CancelToken(flag)};
    // Index 10 asks to stop. parallel_for checks the token before each body, so a body can
    // find the flag set only when it was set between that check and the body: at most once
    // per thread other than the one that set it (a thread that has seen the flag never
    // sees it clear again). How many indices the other threads ran before index 10's body
    // depends on scheduling alone (under ThreadSanitizer one thread can run several while
    // the other waits), so the count is bounded only from below.
    CHECK_THROWS_AS(shbake::parallel_for(exec, ran.size(),
                                         [&](std::size_t i) {
                                           if (flag.load() != 0) ++late;
                                           ran[i] = 1;
                                           if (i == 10) flag = SIGINT;
                                         }),
                    shbake::Cancelled);
    int count = 0;
    for (const auto& r : ran) count += r.load();
    INFO(threads << " threads: " << count << " indices ran, " << late.load() << " after the flag was set");
    CHECK(ran[10].load() == 1);
    CHECK(late.load() <= threads - 1);
    // Indices 0..10 were handed out before the flag was set; each other thread may have
    // found it set between taking an index and starting its body.
    CHECK(count >= 11 - (threads - 1));
    CHECK(count < static_cast<int>(ran.size()));
  }
}

}  // namespace t_unit_core_cancel_test
