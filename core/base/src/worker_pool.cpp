#include "topomatch/base/worker_pool.hpp"

#include <algorithm>
#include <cassert>

namespace topomatch {

WorkerPool::WorkerPool(unsigned workers, std::size_t capacity, unsigned fast_workers)
    : capacity_(capacity), slow_threads_(workers) {
  assert(workers >= 1 && capacity >= 1);
  const unsigned threads = workers + fast_workers;
  threads_.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() { stop(); }

bool WorkerPool::try_submit(std::function<void()> job, Lane lane) {
  {
    std::lock_guard lock(mutex_);
    auto& queue = lane == Lane::slow ? slow_ : fast_;
    if (stopping_ || queue.size() >= capacity_) return false;
    queue.push_back(std::move(job));
  }
  // One worker: every idle one waits on the same condition, so where the one
  // woken cannot take the job (the slow lane full), none could.
  wake_.notify_one();
  return true;
}

void WorkerPool::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
  threads_.clear();
}

void WorkerPool::work() {
  for (;;) {
    std::function<void()> job;
    bool slow = false;
    {
      std::unique_lock lock(mutex_);
      const auto slow_allowed = [this] { return !slow_.empty() && running_slow_ < slow_threads_; };
      wake_.wait(lock, [&] { return !fast_.empty() || slow_allowed() || (stopping_ && slow_.empty()); });
      if (!fast_.empty()) {
        job = std::move(fast_.front());
        fast_.pop_front();
      } else if (slow_allowed()) {
        job = std::move(slow_.front());
        slow_.pop_front();
        slow = true;
        ++running_slow_;
      } else {
        return;  // stopping and drained
      }
      ++running_;
    }
    job();  // jobs catch their own failures: Service::handle_request never throws
    {
      std::lock_guard lock(mutex_);
      --running_;
      if (slow) --running_slow_;
    }
    // A slow job waiting for this one's lane (one freed: one worker).
    if (slow) wake_.notify_one();
  }
}

std::size_t WorkerPool::depth() const {
  std::lock_guard lock(mutex_);
  return fast_.size() + slow_.size() + running_;
}

}  // namespace topomatch
