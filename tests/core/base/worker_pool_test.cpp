#include "topomatch/base/worker_pool.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

using topomatch::WorkerPool;
using namespace std::chrono_literals;

namespace {

/// Waits up to two seconds for `done`.
bool eventually(const std::atomic<bool>& done) {
  for (int i = 0; i < 200 && !done.load(); ++i) std::this_thread::sleep_for(10ms);
  return done.load();
}

}  // namespace

TEST_CASE("worker pool: slow jobs never hold the fast workers, fast jobs pass them", "[base][pool]") {
  WorkerPool pool(1, 8, 1);
  CHECK(pool.slow_threads() == 1);
  CHECK(pool.threads() == 2);
  std::promise<void> release;
  const std::shared_future<void> released = release.get_future().share();
  std::atomic<int> slow_started{0};
  std::atomic<bool> fast_done{false};
  for (int i = 0; i < 3; ++i)
    REQUIRE(pool.try_submit(
        [&, released] {
          ++slow_started;
          released.wait();
        },
        WorkerPool::Lane::slow));
  for (int i = 0; i < 100 && slow_started.load() == 0; ++i) std::this_thread::sleep_for(10ms);
  REQUIRE(slow_started.load() == 1);
  // The fast worker takes no slow job: the other slow ones wait.
  REQUIRE(pool.try_submit([&] { fast_done = true; }, WorkerPool::Lane::fast));
  CHECK(eventually(fast_done));
  std::this_thread::sleep_for(50ms);
  CHECK(slow_started.load() == 1);
  CHECK(pool.depth() == 3);
  release.set_value();
  pool.stop();
  CHECK(slow_started.load() == 3);
  CHECK(pool.depth() == 0);
}

TEST_CASE("worker pool: each lane's queue is bounded, one worker serves both lanes", "[base][pool]") {
  WorkerPool pool(1, 2);
  CHECK(pool.slow_threads() == 1);
  std::promise<void> release;
  const std::shared_future<void> released = release.get_future().share();
  std::atomic<bool> running{false};
  REQUIRE(pool.try_submit([&, released] { running = true; released.wait(); }, WorkerPool::Lane::slow));
  REQUIRE(eventually(running));
  CHECK(pool.try_submit([] {}, WorkerPool::Lane::slow));
  CHECK(pool.try_submit([] {}, WorkerPool::Lane::slow));
  CHECK_FALSE(pool.try_submit([] {}, WorkerPool::Lane::slow));  // the slow lane is full
  std::atomic<int> fast{0};
  CHECK(pool.try_submit([&] { ++fast; }, WorkerPool::Lane::fast));
  CHECK(pool.try_submit([&] { ++fast; }, WorkerPool::Lane::fast));
  CHECK_FALSE(pool.try_submit([] {}, WorkerPool::Lane::fast));  // and so is the fast one
  release.set_value();
  pool.stop();
  CHECK(fast.load() == 2);
  CHECK_FALSE(pool.try_submit([] {}));  // stopped
}

TEST_CASE("worker pool: slow jobs use every worker, fast ones every thread", "[base][pool]") {
  WorkerPool pool(2, 8, 1);
  CHECK(pool.slow_threads() == 2);
  CHECK(pool.threads() == 3);
  std::promise<void> release;
  const std::shared_future<void> released = release.get_future().share();
  std::atomic<int> slow_started{0};
  for (int i = 0; i < 3; ++i)
    REQUIRE(pool.try_submit([&, released] { ++slow_started; released.wait(); }, WorkerPool::Lane::slow));
  for (int i = 0; i < 200 && slow_started.load() < 2; ++i) std::this_thread::sleep_for(10ms);
  CHECK(slow_started.load() == 2);  // both workers, not the fast one
  std::atomic<bool> fast{false};
  REQUIRE(pool.try_submit([&] { fast = true; }));
  CHECK(eventually(fast));
  release.set_value();
  pool.stop();
  CHECK(slow_started.load() == 3);
}
