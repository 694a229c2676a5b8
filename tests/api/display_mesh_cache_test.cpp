#include "topomatch/api/display_mesh_cache.hpp"

#include <catch2/catch.hpp>

#include <thread>
#include <vector>

using topomatch::api::DisplayMeshCache;

namespace {
std::shared_ptr<const std::string> bytes(std::size_t n, char c = 'x') {
  return std::make_shared<const std::string>(n, c);
}
}  // namespace

TEST_CASE("DisplayMeshCache keeps what fits and gives it back", "[api][display_mesh_cache]") {
  DisplayMeshCache cache(100);
  CHECK(cache.get("a") == nullptr);
  cache.put("a", bytes(40, 'a'));
  cache.put("b", bytes(40, 'b'));
  REQUIRE(cache.get("a"));
  CHECK(*cache.get("a") == std::string(40, 'a'));
  CHECK(cache.bytes() == 80);
  CHECK(cache.entries() == 2);
  // Replacing a key counts its new size only.
  cache.put("a", bytes(10, 'A'));
  CHECK(cache.bytes() == 50);
  CHECK(*cache.get("a") == std::string(10, 'A'));
}

TEST_CASE("DisplayMeshCache drops the least recently used first", "[api][display_mesh_cache]") {
  DisplayMeshCache cache(100);
  cache.put("a", bytes(40));
  cache.put("b", bytes(40));
  CHECK(cache.get("a"));     // a is now the most recent
  cache.put("c", bytes(40));  // 120 > 100: b goes
  CHECK(cache.get("b") == nullptr);
  CHECK(cache.get("a"));
  CHECK(cache.get("c"));
  CHECK(cache.bytes() == 80);
  cache.put("d", bytes(100));  // exactly the budget: everything else goes
  CHECK(cache.entries() == 1);
  CHECK(cache.get("d"));
}

TEST_CASE("DisplayMeshCache keeps nothing larger than its budget, and nothing at 0", "[api][display_mesh_cache]") {
  DisplayMeshCache cache(100);
  cache.put("a", bytes(50));
  cache.put("big", bytes(101));
  CHECK(cache.get("big") == nullptr);
  CHECK(cache.get("a"));  // nothing was dropped for it
  DisplayMeshCache none(0);
  none.put("a", bytes(1));
  CHECK(none.entries() == 0);
  none.put("empty", bytes(0));  // a zero-byte entry fits a zero budget
  CHECK(none.bytes() == 0);
}

TEST_CASE("DisplayMeshCache stays within its budget under concurrent use", "[api][display_mesh_cache]") {
  DisplayMeshCache cache(1000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&cache, t] {
      for (int i = 0; i < 2000; ++i) {
        const std::string key = std::to_string((i * 7 + t) % 50);
        if (auto hit = cache.get(key)) {
          CHECK(hit->size() == 10 + static_cast<std::size_t>(std::stoi(key)));
        } else {
          cache.put(key, bytes(10 + static_cast<std::size_t>(std::stoi(key))));
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  CHECK(cache.bytes() <= 1000);
  CHECK(cache.entries() > 0);
}
