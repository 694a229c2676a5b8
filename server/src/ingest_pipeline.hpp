// The shape of `topomatch ingest` and `reindex` (issue 5): N worker threads
// turn items into results (read, hash, extract), one thread commits them, and
// a progress line with rate and ETA runs on stderr.
#pragma once

#include "topomatch/error.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace topomatch::cli {

/// "LABEL [#####     ] 12/200  3.4/s  ETA 55 s" on stderr. On a terminal it
/// redraws in place at most 10 times a second; otherwise it prints a line at
/// every tenth of the way, so that logs stay short. Not thread-safe: only the
/// committing thread calls it.
class RateProgress {
public:
  RateProgress(std::string label, std::size_t total, bool enabled);
  ~RateProgress();
  RateProgress(const RateProgress&) = delete;
  RateProgress& operator=(const RateProgress&) = delete;
  void advance();

private:
  void draw(bool final_line);
  std::string label_;
  std::size_t total_ = 0, done_ = 0, last_tenth_ = 0;
  bool enabled_ = false, tty_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// `work()`, with any exception (allocation failure, a third-party throw)
/// turned into an internal_error result: for `produce` functions, which run on
/// worker threads and whose failures should be that item's, not the batch's.
/// `Result` must be constructible from an Error.
template <class Result, class Work>
Result result_or_internal_error(Work&& work) {
  try {
    return work();
  } catch (const std::exception& e) {
    return Error{ErrorCode::internal_error, std::string("unexpected exception: ") + e.what()};
  } catch (...) {
    return Error{ErrorCode::internal_error, "unexpected exception"};
  }
}

/// Runs `produce(i)` for every i in [0, count) on `jobs` threads and hands each
/// result to `consume(i, result)` on the calling thread, in completion order.
/// At most `2 * jobs` results wait at a time, so that memory stays bounded when
/// committing is slower than producing. Callers should turn per-item failures
/// into results; if `produce` or `consume` throws anyway, the pipeline stops
/// handing out items, joins its threads and rethrows the first exception on the
/// calling thread (an exception escaping a worker would be std::terminate, and
/// a consumer that stops draining would leave the workers blocked forever).
template <class Result>
void run_pipeline(std::size_t count, unsigned jobs, const std::function<Result(std::size_t)>& produce,
                  const std::function<void(std::size_t, Result&&)>& consume) {
  if (count == 0) return;
  jobs = std::max(1u, jobs);
  const std::size_t capacity = 2 * static_cast<std::size_t>(jobs);
  std::mutex mutex;
  std::condition_variable ready, space;
  std::deque<std::pair<std::size_t, Result>> queue;
  std::size_t next = 0;
  bool stop = false;
  std::exception_ptr failure;
  const auto fail = [&](std::exception_ptr e) {
    std::lock_guard lock(mutex);
    if (!failure) failure = std::move(e);
    stop = true;
    ready.notify_all();
    space.notify_all();
  };
  std::vector<std::jthread> workers;
  for (unsigned w = 0; w < jobs && w < count; ++w) {
    workers.emplace_back([&] {
      for (;;) {
        std::size_t i;
        {
          std::unique_lock lock(mutex);
          if (stop || next >= count) return;
          i = next++;
        }
        std::optional<Result> r;
        try {
          r.emplace(produce(i));
        } catch (...) {
          fail(std::current_exception());
          return;
        }
        std::unique_lock lock(mutex);
        space.wait(lock, [&] { return stop || queue.size() < capacity; });
        if (stop) return;
        queue.emplace_back(i, std::move(*r));
        ready.notify_one();
      }
    });
  }
  for (std::size_t done = 0; done < count; ++done) {
    std::unique_lock lock(mutex);
    ready.wait(lock, [&] { return failure || !queue.empty(); });
    if (failure) break;
    auto item = std::move(queue.front());
    queue.pop_front();
    space.notify_one();
    lock.unlock();
    try {
      consume(item.first, std::move(item.second));
    } catch (...) {
      fail(std::current_exception());
      break;
    }
  }
  workers.clear();  // joins; every worker has returned or finds stop set
  if (failure) std::rethrow_exception(failure);
}

}  // namespace topomatch::cli
