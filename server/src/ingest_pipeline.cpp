// Progress line of ingest_pipeline.hpp.
#include "ingest_pipeline.hpp"

#include <cstdio>
#include <unistd.h>

namespace topomatch::cli {

RateProgress::RateProgress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && total > 0),
      tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

RateProgress::~RateProgress() {
  if (enabled_ && tty_ && done_ > 0) std::fputc('\n', stderr);
}

void RateProgress::advance() {
  ++done_;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (done_ == total_ || now - last_draw_ >= std::chrono::milliseconds(100)) {
      last_draw_ = now;
      draw(false);
    }
    return;
  }
  const std::size_t tenth = done_ * 10 / total_;
  if (tenth != last_tenth_ || done_ == total_) {
    last_tenth_ = tenth;
    draw(true);
  }
}

void RateProgress::draw(bool final_line) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? static_cast<double>(done_) / seconds : 0.0;
  constexpr int width = 24;
  const int filled = static_cast<int>(width * done_ / total_);
  char eta[32] = "ETA -";
  if (rate > 0 && done_ < total_) {
    std::snprintf(eta, sizeof eta, "ETA %.0f s", static_cast<double>(total_ - done_) / rate);
  } else if (done_ == total_) {
    std::snprintf(eta, sizeof eta, "%.1f s", seconds);
  }
  std::fprintf(stderr, "%s%s [%.*s%*s] %zu/%zu  %.2f/s  %s%s", tty_ ? "\r" : "", label_.c_str(), filled,
               "########################", width - filled, "", done_, total_, rate, eta,
               final_line ? "\n" : "\x1b[K");
  std::fflush(stderr);
}

}  // namespace topomatch::cli
