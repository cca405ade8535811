// SPDX-License-Identifier: MIT
// `--progress auto|always|never`: progress and ETA of long work on stderr. auto shows it
// when stderr is a terminal. On a terminal one status line is rewritten in place (at most
// ten times a second) and cleared before any other message; otherwise (always, redirected)
// a line is printed when each item starts and ends. The ETA is the elapsed time scaled by
// the estimated cost still to do (bake::PlanItem::cost): a guide, not a promise.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

namespace shbake::cli {

enum class ProgressMode { automatic, always, never };

/// --progress on `app`, bound to `mode`.
void add_progress_option(CLI::App& app, ProgressMode& mode);

class Progress {
 public:
  /// `quiet` (-q) turns progress off whatever the mode.
  Progress(ProgressMode mode, bool quiet, std::string command, double total_cost);
  ~Progress();

  bool enabled() const noexcept { return enabled_; }
  void start_item(const std::string& name, std::size_t position, std::size_t count, double cost);
  /// Fraction of the current item done, 0..1.
  void update(double fraction);
  void finish_item(const std::string& status);
  /// Removes the status line (terminal) so that another message can be printed.
  void clear();

 private:
  void draw(bool force);
  std::string eta_text() const;

  bool enabled_ = false;
  bool terminal_ = false;
  std::string command_;
  double total_ = 0;
  double done_ = 0;          ///< cost of the finished items
  double current_cost_ = 0;
  double fraction_ = 0;
  std::string label_;
  bool line_shown_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace shbake::cli
