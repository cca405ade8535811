// SPDX-License-Identifier: MIT
// Cooperative cancellation. The owner of a run (the CLI's main, cli/signals.h) keeps a
// std::atomic<int> that becomes a signal number when the run is asked to stop (SIGINT,
// SIGTERM); work receives a CancelToken that reads it, carried in Exec (core/parallel.h) and
// io::WriteOptions, and checks it between units of work: parallel_for before each index,
// project_map before each strip, a bake before each item, an atomic writer before it renames
// its temporary file into place. check() throws Cancelled, which is deliberately not a
// shbake::Error: code that turns an Error into "this item failed, go on" must let it pass,
// so a cancelled run stops instead of carrying on with the next item.
//
// Reading the flag is one relaxed atomic load: checks are cheap enough for every strip or
// parallel_for index. A default-constructed token is never cancelled.
#pragma once

#include <atomic>
#include <exception>
#include <string>

namespace shbake {

/// Thrown by CancelToken::check once the run was asked to stop.
class Cancelled : public std::exception {
 public:
  explicit Cancelled(int signal);
  int signal() const noexcept { return signal_; }
  /// "interrupted by SIGINT" / "terminated by SIGTERM" / "stopped by signal N".
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  int signal_;
  std::string message_;
};

class CancelToken {
 public:
  constexpr CancelToken() noexcept = default;
  /// A token reading `signal` (0: carry on; otherwise the signal that asked to stop), which
  /// must outlive every copy of the token.
  explicit constexpr CancelToken(const std::atomic<int>& signal) noexcept : signal_(&signal) {}

  /// 0, or the number of the signal that asked the run to stop.
  int signal() const noexcept { return signal_ ? signal_->load(std::memory_order_relaxed) : 0; }
  bool cancelled() const noexcept { return signal() != 0; }
  /// Throws Cancelled if the run was asked to stop.
  void check() const {
    if (const int s = signal()) throw Cancelled(s);
  }

 private:
  const std::atomic<int>* signal_ = nullptr;
};

}  // namespace shbake
