// The one way topomatch shares a computation out over threads. An
// exception escaping a std::thread calls std::terminate, and the per-point
// and per-entry work allocates (a huge upload can throw bad_alloc on any
// thread), so each thread's exception is caught where it is thrown and carried
// back to the caller, whose own boundary (describe's try, the api's
// never-throw wrapper) then handles it like one from a single thread.
#pragma once

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace topomatch {

/// Calls `fn(t)` once for every t in [0, threads), each on its own thread
/// (t = 0 on the calling one; threads = 0 counts as 1), and returns when all
/// have returned. If any call throws, the first exception caught is rethrown
/// here after every thread has been joined; later ones are dropped. The
/// others are not interrupted: fn shares work through its own counter, which
/// they simply run to the end. Throws std::system_error when a thread cannot
/// be started (after joining those that were).
template <class Fn>
void run_on_threads(unsigned threads, Fn&& fn) {
  std::exception_ptr first;
  std::mutex first_mutex;
  auto guarded = [&](unsigned t) noexcept {
    try {
      fn(t);
    } catch (...) {
      const std::lock_guard lock(first_mutex);
      if (!first) first = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> pool;
    pool.reserve(threads > 1 ? threads - 1 : 0);
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(guarded, t);
    guarded(0);
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace topomatch
