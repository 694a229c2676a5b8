// A progress bar on stderr for long CLI runs (eval, search over many files).
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace topomatch::cli {

/// Counts finished steps out of `total` and redraws one stderr line: a bar,
/// the count and the elapsed time. On a terminal it redraws in place; else it
/// prints a line at every tenth, so that logs stay short. Thread-safe.
class ProgressBar {
public:
  ProgressBar(std::string label, std::size_t total, bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void advance(std::size_t steps = 1);

private:
  void draw_locked(bool final_line);

  std::mutex mutex_;
  std::string label_;
  std::size_t total_ = 0, done_ = 0, last_tenth_ = 0;
  bool enabled_ = true, tty_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace topomatch::cli
