// A fixed set of threads for CPU-heavy requests (extraction, ranking), kept
// apart from the I/O threads so that a slow upload never stalls accepts or
// cheap requests. Two lanes: slow jobs (extractions, tens of ms to seconds)
// run on at most `workers` threads at once; `fast_workers` more threads take
// only fast jobs (a ranking by stored id, about a millisecond), so those never
// wait behind slow ones, and every thread takes a fast job before a slow one.
// A fast thread costs a core little: its jobs are short. Each lane's queue is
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
  /// `workers` >= 1 threads for either lane plus `fast_workers` for fast jobs
  /// only; at most `capacity` >= 1 jobs waiting in each lane (not counting
  /// running ones).
  WorkerPool(unsigned workers, std::size_t capacity, unsigned fast_workers = 0);
  /// Finishes every queued job, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  enum class Lane { fast, slow };
  /// Queues `job` in its lane; false (and `job` is dropped) when that lane's
  /// queue is full or the pool is stopping.
  bool try_submit(std::function<void()> job, Lane lane = Lane::fast);
  /// Threads slow jobs may hold at once, and threads in all.
  unsigned slow_threads() const noexcept { return slow_threads_; }
  unsigned threads() const noexcept { return static_cast<unsigned>(threads_.size()); }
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
