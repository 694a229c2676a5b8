// Many independent items through a few worker threads into one consumer:
// the shape of ingest, reindex and the evaluation's extraction. Beside
// run_on_threads.hpp (every thread runs the same loop), the one other way
// topomatch spreads work over threads.
#pragma once

#include "topomatch/base/error.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace topomatch {

/// `work()`, with any exception (allocation failure, a third-party throw)
/// turned into an internal_error result: for `produce` functions, which run on
/// worker threads and whose failures should be that item's, not the batch's.
/// `Result` must be constructible from an Error (a variant holding one) or
/// from std::unexpected<Error> (an Expected).
template <class Result, class Work>
Result result_or_internal_error(Work&& work) {
  const auto failed = [](std::string message) {
    Error error{ErrorCode::internal_error, std::move(message)};
    if constexpr (std::is_constructible_v<Result, std::unexpected<Error>>) return Result(std::unexpected(std::move(error)));
    else return Result(std::move(error));
  };
  try {
    return work();
  } catch (const std::exception& e) {
    return failed(std::string("unexpected exception: ") + e.what());
  } catch (...) {
    return failed("unexpected exception");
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

}  // namespace topomatch
