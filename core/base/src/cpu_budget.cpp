#include "topomatch/base/cpu_budget.hpp"

#include <pthread.h>

#include <string>

namespace topomatch {

namespace {
std::chrono::nanoseconds cpu_now(clockid_t clock) noexcept {
  timespec t{};
  if (::clock_gettime(clock, &t) != 0) return std::chrono::nanoseconds{0};
  return std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec);
}
}  // namespace

// The creator's clock id rather than CLOCK_THREAD_CPUTIME_ID, so that a
// helper thread of a parallel step checks the budget of the request's thread,
// not its own.
CpuBudget::CpuBudget(std::chrono::milliseconds limit) : limit_(limit) {
  if (::pthread_getcpuclockid(::pthread_self(), &clock_) != 0) clock_ = CLOCK_THREAD_CPUTIME_ID;
  start_ = cpu_now(clock_);
}

std::chrono::nanoseconds CpuBudget::used() const noexcept { return cpu_now(clock_) - start_; }

bool CpuBudget::exceeded() const noexcept { return cancelled() || (limit_.count() > 0 && used() > limit_); }

Expected<void> CpuBudget::check(std::string_view stage) const {
  if (!exceeded()) return {};
  if (cancelled())
    return make_error(ErrorCode::budget_exceeded,
                      "stopped during " + std::string(stage) + ": the client closed the connection");
  return make_error(ErrorCode::budget_exceeded,
                    "the mesh costs more than the CPU-time budget of " + std::to_string(limit_.count()) +
                        " ms (used up during " + std::string(stage) + "); send a smaller mesh");
}

Expected<void> check_budget(const CpuBudget* budget, std::string_view stage) {
  return budget ? budget->check(stage) : Expected<void>{};
}

}  // namespace topomatch
