#include "topomatch/base/cpu_budget.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

using namespace topomatch;
using namespace std::chrono_literals;

namespace {
/// Burns CPU on the calling thread for about `wanted` of CPU time.
void burn(std::chrono::nanoseconds wanted, const CpuBudget& clock) {
  volatile double sink = 0;
  while (clock.used() < wanted) {
    for (int i = 0; i < 10000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  }
}
}  // namespace

TEST_CASE("CpuBudget counts the creating thread's CPU time, not sleep", "[core][base][cpu_budget]") {
  CpuBudget budget(20ms);
  std::this_thread::sleep_for(50ms);
  CHECK_FALSE(budget.exceeded());
  CHECK(budget.check("sleeping"));
  burn(25ms, budget);
  CHECK(budget.exceeded());
  const auto refused = budget.check("the sweep");
  REQUIRE_FALSE(refused);
  CHECK(refused.error().code == ErrorCode::budget_exceeded);
  CHECK(refused.error().message.find("20 ms") != std::string::npos);
  CHECK(refused.error().message.find("the sweep") != std::string::npos);
}

TEST_CASE("CpuBudget: another thread reads the creator's clock, 0 is no limit", "[core][base][cpu_budget]") {
  CpuBudget budget(5ms);
  std::atomic<bool> seen{true};
  // A helper that burns its own CPU does not use up the creator's budget.
  std::thread helper([&] {
    CpuBudget own(0ms);
    burn(30ms, own);
    seen = budget.exceeded();
  });
  helper.join();
  CHECK_FALSE(seen);
  CpuBudget unlimited(0ms);
  burn(10ms, unlimited);
  CHECK_FALSE(unlimited.exceeded());
  CHECK(unlimited.check("anything"));
}

TEST_CASE("check_budget: no budget always passes, a spent one names the stage", "[core][base][cpu_budget]") {
  CHECK(check_budget(nullptr, "parsing"));
  CpuBudget budget(1ms);
  burn(5ms, budget);
  const auto spent = check_budget(&budget, "parsing");
  REQUIRE_FALSE(spent);
  CHECK(spent.error().code == ErrorCode::budget_exceeded);
  CHECK(spent.error().message.find("during parsing") != std::string::npos);
}

TEST_CASE("CpuBudget: a cancelled budget stops the work at its next check, with or without a limit",
          "[core][base][cpu_budget]") {
  std::atomic<bool> gone{false};
  CpuBudget unlimited(0ms);
  unlimited.cancel_on(&gone);
  CHECK(unlimited.check("parsing"));
  gone = true;
  CHECK(unlimited.cancelled());
  CHECK(unlimited.exceeded());
  const auto stopped = unlimited.check("repairing");
  REQUIRE_FALSE(stopped);
  CHECK(stopped.error().code == ErrorCode::budget_exceeded);
  CHECK(stopped.error().message.find("repairing") != std::string::npos);
  CHECK(stopped.error().message.find("the client closed the connection") != std::string::npos);
  CpuBudget roomy(10'000ms);
  roomy.cancel_on(&gone);
  CHECK_FALSE(roomy.check("describing"));
}
