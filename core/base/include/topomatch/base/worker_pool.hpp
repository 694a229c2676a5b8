// A fixed set of threads for CPU-heavy requests (extraction, ranking), kept
// apart from the I/O threads so that a slow upload never stalls accepts or
// cheap requests. Two lanes: slow jobs (extractions, tens of ms to seconds)
// may run on at most `slow_threads` workers at once, so that with two or more
// workers one is always free for fast jobs (a ranking by stored id, about a
// millisecond), which a worker takes before any slow one. Each lane's queue is
// bounded: when it is full, try_submit refuses at once and the caller answers
// 503 instead of letting work pile up.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace topomatch {

class WorkerPool {
public:
  /// `threads` >= 1 workers; at most `capacity` >= 1 jobs waiting in each
  /// lane (not counting running ones); slow jobs on at most `slow_threads`
  /// workers at once (0: threads - 1, and at least 1).
  WorkerPool(unsigned threads, std::size_t capacity, unsigned slow_threads = 0);
  /// Finishes every queued job, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  enum class Lane { fast, slow };
  /// Queues `job` in its lane; false (and `job` is dropped) when that lane's
  /// queue is full or the pool is stopping.
  bool try_submit(std::function<void()> job, Lane lane = Lane::fast);
  /// Workers slow jobs may hold at once.
  unsigned slow_threads() const noexcept { return slow_threads_; }
  /// Stops taking jobs, finishes the queued ones and joins the threads. Idempotent.
  void stop();
  /// Jobs waiting or running: the queue depth /metrics shows.
  std::size_t depth() const;

private:
  void work();

  const std::size_t capacity_;
  unsigned slow_threads_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> fast_, slow_;
  std::size_t running_ = 0;
  std::size_t running_slow_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace topomatch
