// A limit on the CPU time one computation may take, read from the CPU clock
// of the thread that made the budget. Long computations check it between
// steps and give up with budget_exceeded instead of holding a worker for as
// long as the input makes them run.
#pragma once

#include "topomatch/base/error.hpp"

#include <atomic>
#include <chrono>
#include <ctime>
#include <string_view>

namespace topomatch {

class CpuBudget {
public:
  /// Starts counting now, on the calling thread's CPU clock. `limit` <= 0: no limit.
  explicit CpuBudget(std::chrono::milliseconds limit);

  /// CPU time the creating thread has used since construction. Callable from any thread.
  std::chrono::nanoseconds used() const noexcept;
  /// Whether used() is over the limit (never, without a limit), or the work
  /// was cancelled.
  bool exceeded() const noexcept;
  /// Stops the work at its next check once `*flag` is true (the client that
  /// asked for it has gone); the flag must outlive the budget.
  void cancel_on(const std::atomic<bool>* flag) noexcept { cancelled_ = flag; }
  bool cancelled() const noexcept { return cancelled_ && cancelled_->load(std::memory_order_relaxed); }
  std::chrono::milliseconds limit() const noexcept { return limit_; }

  /// budget_exceeded naming `stage` and the limit, when exceeded(); else success.
  Expected<void> check(std::string_view stage) const;

private:
  std::chrono::milliseconds limit_;
  const std::atomic<bool>* cancelled_ = nullptr;
  clockid_t clock_{};
  std::chrono::nanoseconds start_{};
};

/// budget->check(stage), or success without a budget (nullptr): what each
/// step of a computation that may run under one calls.
Expected<void> check_budget(const CpuBudget* budget, std::string_view stage);

}  // namespace topomatch
