// SPDX-License-Identifier: MIT
// Explicit execution context and a work-sharing loop.
//
// Determinism policy (formats/conventions.md, "Determinism"): callers partition work into a
// fixed number of parts that depends only on the problem size, give each part its own
// accumulator and reduce the parts in ascending index order. parallel_for only decides which
// thread runs which part, so results are identical for any thread count.
#pragma once

#include <cstddef>
#include <functional>

#include "core/cancel.h"

namespace shbake {

/// How many threads a kernel may use (threads == 0 means "all hardware threads"), and the
/// token that asks it to stop (core/cancel.h; never cancelled by default).
struct Exec {
  int threads = 0;
  CancelToken cancel{};
};

/// Number of worker threads `exec` resolves to (>= 1).
int resolve_threads(const Exec& exec) noexcept;

/// Calls body(i) once for every i in [0, count), spread over resolve_threads(exec) threads
/// (the calling thread is one of them). Indices are handed out in ascending order but may
/// run concurrently and finish in any order; body must only write state owned by index i.
/// If any call throws, the remaining indices are skipped and the first exception (lowest
/// index among those that threw) is rethrown on the calling thread. exec.cancel is checked
/// before each index: once it is set, the index about to run throws Cancelled instead.
void parallel_for(const Exec& exec, std::size_t count,
                  const std::function<void(std::size_t)>& body);

}  // namespace shbake
