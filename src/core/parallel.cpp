// SPDX-License-Identifier: MIT
#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace shbake {

int resolve_threads(const Exec& exec) noexcept {
  if (exec.threads > 0) return exec.threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

void parallel_for(const Exec& exec, std::size_t count,
                  const std::function<void(std::size_t)>& body) {
  if (count == 0) return;
  const auto nthreads =
      std::min<std::size_t>(static_cast<std::size_t>(resolve_threads(exec)), count);

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr first_error;
  std::size_t first_error_index = count;

  auto worker = [&] {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= count) return;
      try {
        exec.cancel.check();
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (i < first_error_index) {
          first_error_index = i;
          first_error = std::current_exception();
        }
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(nthreads - 1);
  try {
    for (std::size_t t = 1; t < nthreads; ++t) pool.emplace_back(worker);
  } catch (...) {
    // Could not start a thread: stop handing out work, let the started ones finish.
    next.store(count);
    for (auto& th : pool) th.join();
    throw;
  }
  worker();
  for (auto& th : pool) th.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace shbake
