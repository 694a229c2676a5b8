// Wall time for timings that are reported (stage times, request times).
#pragma once

#include <chrono>

namespace topomatch {

using Clock = std::chrono::steady_clock;

/// Milliseconds from `start` to now, on the monotonic clock.
inline double ms_since(Clock::time_point start) noexcept {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace topomatch
