// 32 parallel clients x 50 searches against the real server while each of them
// also ingests a model: no error, no lost ingest.
#include "serve_support.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <random>
#include <set>
#include <sstream>

using namespace topomatch;
using namespace topomatch::testing;
using json = nlohmann::json;

namespace {
/// The lines of a server log other than answered requests (status 2xx): the
/// start-up lines, refusals, drops, warnings, errors. What to read when a
/// client failed, since the log goes with the test's temporary folder.
std::string unusual_lines(const std::string& log) {
  std::istringstream in(log);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const bool answered = line.find(" info ") != std::string::npos &&
                          (line.find(" 200 ") != std::string::npos || line.find(" 201 ") != std::string::npos);
    if (!answered) out += line + "\n";
  }
  return out;
}
}  // namespace

TEST_CASE("serve: 32 clients x 50 searches with concurrent ingest", "[server][serve_load]") {
  TempDir dir;
  write_file(dir / "token", "load-token");
  // Each client has at most one request in flight, so 32 of them never fill a
  // queue of 64: a 503 here would be a server bug, not load.
  ServerProcess server(dir / "models.db", dir / "serve.log",
                       {"--admin-token-file", (dir / "token").string(), "--threads", "2", "--queue", "64"});
  const int port = server.port();
  const std::pair<std::string, std::string> bearer{"Authorization", "Bearer load-token"};
  constexpr int clients = 32;
  constexpr int searches = 50;

  // Meshes first (generation is not what is under test), one per client.
  std::vector<std::string> meshes;
  for (int i = 0; i < clients; ++i) meshes.push_back(generated_off(ShapeKind::creature, 100 + i, 500, 2 + i % 5));
  auto seed = http_call(port, "POST", "/api/v1/admin/models?name=seed", generated_off(ShapeKind::torus, 0, 500), {bearer});
  REQUIRE(seed.status == 201);
  const int seed_id = json::parse(seed.body)["id"].get<int>();

  std::atomic<int> failures{0};
  std::atomic<int> answered{0};
  std::vector<int> ingested(clients, 0);
  std::vector<std::string> first_error(clients);
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i) {
    threads.emplace_back([&, i] {
      // A client stops at its first failure; status 0 is no answer at all (the
      // server closed, or 30 s passed without a byte).
      auto fail = [&](const std::string& step, const HttpReply& reply) {
        ++failures;
        first_error[i] =
            "client " + std::to_string(i) + ", " + step + ": " + std::to_string(reply.status) + " " + reply.body;
      };
      Connection c(port);
      c.send_all(http_request_bytes("POST", "/api/v1/admin/models?name=client" + std::to_string(i), meshes[i],
                                    {bearer}, true));
      auto put = c.read_reply();
      if (put.status != 201) return fail("ingest", put);
      ingested[i] = json::parse(put.body)["id"].get<int>();
      std::mt19937 rng(static_cast<unsigned>(i));
      for (int s = 0; s < searches; ++s) {
        // Mostly stored-id searches (matching only), some uploads (extraction too).
        std::string request = s % 10 == 9 ? http_request_bytes("POST", "/api/v1/search?k=5", meshes[(i + s) % clients],
                                                                 {}, true)
                                           : http_request_bytes("GET",
                                                                "/api/v1/models/" +
                                                                    std::to_string(rng() % 2 ? ingested[i] : seed_id) +
                                                                    "/similar?k=5",
                                                                "", {}, true);
        if (!c.send_all(request)) return fail("search " + std::to_string(s) + " (send)", {});
        auto reply = c.read_reply();
        if (reply.status != 200 || json::parse(reply.body)["results"].empty()) {
          return fail("search " + std::to_string(s), reply);
        }
        ++answered;
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& e : first_error) {
    if (!e.empty()) FAIL_CHECK(e.substr(0, 300));
  }
  if (failures > 0) FAIL_CHECK("server log, answered requests left out:\n" << unusual_lines(server.log_text()));
  CHECK(failures == 0);
  CHECK(answered == clients * searches);

  auto listed = json::parse(http_call(port, "GET", "/api/v1/models?limit=1000").body);
  CHECK(listed["total"] == clients + 1);
  std::set<int> ids;
  for (const auto& m : listed["models"]) ids.insert(m["id"].get<int>());
  for (int id : ingested) CHECK(ids.count(id) == 1);
  CHECK(server.stop() == 0);
}
