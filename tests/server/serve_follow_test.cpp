// Two processes on one database file: what one ingests or deletes reaches the
// other's rankings within --follow-ms (issue: a takedown must take effect
// everywhere).
#include "cli_run.hpp"
#include "serve_support.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <thread>

using namespace topomatch;
using namespace topomatch::testing;
using json = nlohmann::json;

namespace {

/// The ids `similar` ranks for a query model, or nullopt when it answers 404.
std::optional<std::vector<int>> similar_ids(int port, int query) {
  auto r = http_call(port, "GET", "/api/v1/models/" + std::to_string(query) + "/similar?k=50&method=paper");
  if (r.status == 404) return std::nullopt;
  REQUIRE(r.status == 200);
  const json body = json::parse(r.body);
  std::vector<int> ids;
  for (const auto& hit : body.at("results")) ids.push_back(hit.at("id").get<int>());
  return ids;
}

/// Polls `done` every 50 ms for up to `seconds`; true when it held.
template <class F>
bool within(double seconds, F done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

bool contains(const std::vector<int>& ids, int id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); }

/// A scratch folder holding the admin token's file, and the header that sends it.
struct AdminScratch {
  TempDir dir;
  const std::pair<std::string, std::string> bearer{"Authorization", "Bearer let-me-in"};
  AdminScratch() { write_file(dir / "token", "let-me-in\n"); }
  /// serve's arguments with admin on, then `more`.
  std::vector<std::string> admin_args(std::vector<std::string> more) const {
    more.insert(more.begin(), {"--admin-token-file", (dir / "token").string()});
    return more;
  }
};

}  // namespace

TEST_CASE("serve follows ingests and deletes made by other processes on its database", "[server][serve][follow]") {
  const AdminScratch scratch;
  const TempDir& dir = scratch.dir;
  const auto& bearer = scratch.bearer;
  const auto db = dir / "shared.db";
  ServerProcess a(db, dir / "a.log", scratch.admin_args({"--follow-ms", "200"}));
  ServerProcess b(db, dir / "b.log", {"--follow-ms", "200"});

  std::vector<int> ids;
  for (int pose = 0; pose < 3; ++pose) {
    auto r = http_call(a.port(), "POST", "/api/v1/admin/models?name=c" + std::to_string(pose),
                       generated_off(ShapeKind::creature, pose, 1200), {bearer});
    REQUIRE(r.status == 201);
    ids.push_back(json::parse(r.body)["id"].get<int>());
  }
  // Ingested through a: b ranks them within a second.
  std::string last;
  const bool followed = within(3.0, [&] {
    auto seen = similar_ids(b.port(), ids[0]);
    last = seen ? json(*seen).dump() : "404";
    return seen && contains(*seen, ids[1]) && contains(*seen, ids[2]);
  });
  INFO("ids " << json(ids).dump() << ", b ranks " << last);
  CHECK(followed);

  // Removed by the command line while both serve: neither ranks it, nor
  // answers similar for it.
  auto removed = run_topomatch(dir, "remove --db '" + db.string() + "' " + std::to_string(ids[2]));
  INFO(removed.err);
  REQUIRE(removed.exit_code == 0);
  for (const ServerProcess* server : {&a, &b}) {
    CHECK(within(3.0, [&] {
      auto seen = similar_ids(server->port(), ids[0]);
      return seen && !contains(*seen, ids[2]) && !similar_ids(server->port(), ids[2]);
    }));
    CHECK(http_call(server->port(), "GET", "/api/v1/models/" + std::to_string(ids[2])).status == 404);
  }
  CHECK(b.log_text().find("followed") != std::string::npos);
}

TEST_CASE("serve: a SIGKILL during ingests leaves prefilter and database in step after restart",
          "[server][serve][prefilter][crash]") {
  const AdminScratch scratch;
  const TempDir& dir = scratch.dir;
  const auto& bearer = scratch.bearer;
  const auto db = dir / "killed.db";
  const std::vector<std::string> args = scratch.admin_args({"--prefilter-min-models", "0"});
  std::vector<std::string> meshes;
  for (int pose = 0; pose < 10; ++pose) meshes.push_back(generated_off(ShapeKind::creature, pose, 1000, 3 + pose % 3));
  {
    ServerProcess first(db, dir / "first.log", args);
    // Three stored and saved with the graph at a clean stop...
    for (int i = 0; i < 3; ++i)
      REQUIRE(http_call(first.port(), "POST", "/api/v1/admin/models?name=m" + std::to_string(i), meshes[i], {bearer}).status == 201);
    CHECK(first.stop() == 0);
  }
  {
    // ...then more, and a SIGKILL while one is being ingested: the graph
    // file on disk knows none of these.
    ServerProcess second(db, dir / "second.log", args);
    for (int i = 3; i < 7; ++i)
      REQUIRE(http_call(second.port(), "POST", "/api/v1/admin/models?name=m" + std::to_string(i), meshes[i], {bearer}).status == 201);
    std::thread late([&] {
      (void)http_call(second.port(), "POST", "/api/v1/admin/models?name=late", meshes[7], {bearer});
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    second.stop(SIGKILL);
    late.join();
  }
  ServerProcess third(db, dir / "third.log", args);
  // The file was stale (saved with three models) and was reconciled, not trusted.
  CHECK(third.log_text().find("prefilter: loaded") != std::string::npos);
  CHECK(third.log_text().find("reconciled: 0 added") == std::string::npos);
  const json listed = json::parse(http_call(third.port(), "GET", "/api/v1/models?limit=100").body);
  std::vector<int> stored;
  for (const auto& m : listed["models"]) stored.push_back(m["id"].get<int>());
  REQUIRE(stored.size() >= 7);
  // Every stored model is a candidate of every other, and nothing else is.
  for (const int id : stored) {
    auto r = http_call(third.port(), "GET", "/api/v1/models/" + std::to_string(id) + "/similar?k=100");
    REQUIRE(r.status == 200);
    const json body = json::parse(r.body);
    CHECK(body["prefiltered"] == true);
    std::vector<int> ranked;
    for (const auto& hit : body["results"]) ranked.push_back(hit["id"].get<int>());
    CHECK(ranked.size() == stored.size() - 1);
    for (const int other : ranked) CHECK(contains(stored, other));
  }
}

TEST_CASE("serve --follow-ms 0 never follows: another process's ingest stays unseen", "[server][serve][follow]") {
  const AdminScratch scratch;
  const TempDir& dir = scratch.dir;
  const auto& bearer = scratch.bearer;
  const auto db = dir / "shared.db";
  ServerProcess a(db, dir / "a.log", scratch.admin_args({"--follow-ms", "200"}));
  ServerProcess b(db, dir / "b.log", {"--follow-ms", "0"});  // accepted, as --help says
  auto r = http_call(a.port(), "POST", "/api/v1/admin/models?name=c0", generated_off(ShapeKind::creature, 0, 1200),
                     {bearer});
  REQUIRE(r.status == 201);
  const int id = json::parse(r.body)["id"].get<int>();
  // a ranks it at once; b, which never follows, has it in its database but
  // not in its index a second later (409: stored, not indexed).
  const std::string similar = "/api/v1/models/" + std::to_string(id) + "/similar?method=paper";
  CHECK(http_call(a.port(), "GET", similar).status == 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  CHECK(http_call(b.port(), "GET", similar).status == 409);
  CHECK(b.log_text().find("followed") == std::string::npos);
}
