// The progress line of long CLI runs (ingest, reindex, eval, search over many
// files), on stderr: "LABEL [#####     ] 12/200  3.4/s  ETA 55 s".
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace topomatch::cli {

/// On a terminal the line is redrawn in place at most 10 times a second;
/// otherwise a line is printed at every tenth of the way, so that logs stay
/// short. Disabled (label empty, `enabled` false or total 0): prints nothing.
/// Thread-safe.
class Progress {
public:
  Progress(std::string label, std::size_t total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);

  /// Writes `line` (a whole line, its newline included) to `out`, flushed, in
  /// one write: on a terminal the progress line is cleared first and drawn
  /// again after, so that the two never share a line.
  void print(std::string_view line, std::FILE* out);

private:
  void draw_locked(bool final_line);

  std::mutex mutex_;
  std::string label_;
  std::size_t total_ = 0, done_ = 0, last_tenth_ = 0;
  bool enabled_ = false, tty_ = false, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace topomatch::cli
