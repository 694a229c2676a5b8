// The bytes of request bodies the server holds at once (being read, queued,
// being handled), bounded by design rather than by the connection count: a
// body that would take the total past the budget is refused (503 busy,
// Retry-After) before it is read, or as soon as a chunked one grows past it.
#pragma once

#include <atomic>
#include <cstddef>

namespace topomatch::http {

class BodyBudget {
public:
  explicit BodyBudget(std::size_t limit) : limit_(limit) {}
  /// Takes `n` more bytes; false (and nothing taken) past the limit.
  bool take(std::size_t n) noexcept {
    std::size_t held = held_.load(std::memory_order_relaxed);
    do {
      if (n > limit_ || held > limit_ - n) return false;
    } while (!held_.compare_exchange_weak(held, held + n, std::memory_order_relaxed));
    return true;
  }
  void give(std::size_t n) noexcept { held_.fetch_sub(n, std::memory_order_relaxed); }
  std::size_t held() const noexcept { return held_.load(std::memory_order_relaxed); }
  std::size_t limit() const noexcept { return limit_; }

private:
  const std::size_t limit_;
  std::atomic<std::size_t> held_{0};
};

}  // namespace topomatch::http
