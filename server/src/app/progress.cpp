#include "progress.hpp"

#include "topomatch/base/ms_since.hpp"

#include <cstdio>
#include <unistd.h>

namespace topomatch::cli {

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 0 && !label_.empty()),
      tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() {
  std::lock_guard lock(mutex_);
  if (enabled_ && tty_ && done_ > 0) std::fputc('\n', stderr);
}

void Progress::advance(std::size_t steps) {
  std::lock_guard lock(mutex_);
  done_ += steps;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    // Redrawing more than ~10 times a second only costs terminal time.
    if (done_ >= total_ || now - last_draw_ >= std::chrono::milliseconds(100)) {
      last_draw_ = now;
      draw_locked(false);
    }
    return;
  }
  const std::size_t tenth = done_ * 10 / total_;
  if (tenth != last_tenth_ || done_ == total_) {
    last_tenth_ = tenth;
    draw_locked(true);
  }
}

void Progress::print(std::string_view line, std::FILE* out) {
  std::lock_guard lock(mutex_);
  const bool redraw = enabled_ && tty_ && drawn_;
  if (redraw) {
    std::fputs("\r\x1b[K", stderr);
    std::fflush(stderr);
  }
  std::fwrite(line.data(), 1, line.size(), out);
  std::fflush(out);
  if (redraw) draw_locked(false);
}

void Progress::draw_locked(bool final_line) {
  drawn_ = true;
  const std::size_t done = done_ < total_ ? done_ : total_;
  const double seconds = ms_since(start_) / 1000.0;
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  constexpr int width = 24;
  const int filled = static_cast<int>(width * done / total_);
  char eta[32] = "ETA -";
  if (rate > 0 && done < total_) {
    std::snprintf(eta, sizeof eta, "ETA %.0f s", static_cast<double>(total_ - done) / rate);
  } else if (done == total_) {
    std::snprintf(eta, sizeof eta, "%.1f s", seconds);
  }
  std::fprintf(stderr, "%s%s [%.*s%*s] %zu/%zu  %.2f/s  %s%s", tty_ ? "\r" : "", label_.c_str(), filled,
               "########################", width - filled, "", done, total_, rate, eta,
               final_line ? "\n" : "\x1b[K");
  std::fflush(stderr);
}

}  // namespace topomatch::cli
