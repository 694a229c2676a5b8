#include "eval_progress.hpp"

#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace topomatch::cli {

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 0), tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {
  if (enabled_ && tty_) draw_locked(false);
}

ProgressBar::~ProgressBar() {
  std::lock_guard lock(mutex_);
  if (enabled_) draw_locked(true);
}

void ProgressBar::advance(std::size_t steps) {
  std::lock_guard lock(mutex_);
  done_ += steps;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    // Redrawing more than ~10 times a second only costs terminal time.
    if (done_ < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw_locked(false);
  } else {
    const std::size_t tenth = done_ * 10 / total_;
    if (tenth > last_tenth_ && done_ < total_) {
      last_tenth_ = tenth;
      draw_locked(false);
    }
  }
}

void ProgressBar::draw_locked(bool final_line) {
  constexpr int width = 30;
  const std::size_t done = done_ < total_ ? done_ : total_;
  const int filled = static_cast<int>(static_cast<double>(done) / static_cast<double>(total_) * width);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < width) bar += '>';
  bar.resize(width, ' ');
  char line[256];
  std::snprintf(line, sizeof line, "%s [%s] %zu/%zu %.1fs", label_.c_str(), bar.c_str(), done, total_, seconds);
  if (tty_)
    std::cerr << '\r' << line << "\x1b[K" << (final_line ? "\n" : "") << std::flush;
  else
    std::cerr << line << '\n' << std::flush;
}

}  // namespace topomatch::cli
