#include "topomatch/storage/schema.hpp"

#include "sqlite_inspect.hpp"
#include "storage_fixtures.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace topomatch;
using namespace topomatch::storage;
using topomatch::storage::testing::synthetic_model;

TEST_CASE("stored meshes are zstd-compressed and read back byte for byte", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "meshes.db";
  auto store = Store::open(db);
  REQUIRE(store);
  NewModel m = synthetic_model(3);
  m.mesh_bytes = "OFF\n4000 0 0\n";
  for (int i = 0; i < 4000; ++i) m.mesh_bytes += std::to_string(i % 97) + ".125 " + std::to_string(i % 13) + ".5 1.0\n";
  m.sha256 = sha256_hex(std::as_bytes(std::span(m.mesh_bytes.data(), m.mesh_bytes.size())));
  auto put = store->put(m);
  REQUIRE(put);
  auto back = store->mesh_bytes(put->id);
  REQUIRE(back);
  REQUIRE(back->has_value());
  CHECK(**back == m.mesh_bytes);
  const auto stored = topomatch::testing::query_int(db, "SELECT length(bytes) FROM meshes WHERE model_id = " +
                                                                     std::to_string(put->id));
  CHECK(stored * 3 < static_cast<std::int64_t>(m.mesh_bytes.size()));
  // A damaged frame is a corrupt record, not a crash or garbage.
  topomatch::testing::exec_sql(db, "UPDATE meshes SET bytes = x'28b52ffd0000' WHERE model_id = " +
                                                std::to_string(put->id));
  auto damaged = store->mesh_bytes(put->id);
  REQUIRE_FALSE(damaged);
  CHECK(damaged.error().code == ErrorCode::corrupt_record);
}

TEST_CASE("a version 3 database migrates to the current one: raw meshes still read, the change log starts", "[storage][store][migration]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "v3.db";
  topomatch::testing::exec_sql(db, schema::sql_up_to(3));
  topomatch::testing::exec_sql(
      db, "INSERT INTO models(name, format, sha256, vertices, faces, report) VALUES('old.off', 'off', 'ab', 1, 1, x'00');"
          "INSERT INTO meshes(model_id, bytes) VALUES(1, 'OFF raw bytes');");
  auto store = Store::open(db);
  REQUIRE(store);
  CHECK(topomatch::testing::query_int(db, "PRAGMA user_version") == Store::schema_version);
  auto raw = store->mesh_bytes(1);
  REQUIRE(raw);
  CHECK(raw->value() == "OFF raw bytes");
  CHECK(store->last_change().value() == 0);
  REQUIRE(store->remove(1));
  auto changes = store->changes_since(0);
  REQUIRE(changes);
  REQUIRE(changes->size() == 1);
  CHECK(changes->front().removed);
  CHECK(changes->front().id == 1);
}

TEST_CASE("the change log keeps its last entries, and a version 4 database's long log is cut on migration", "[storage][store][migration]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "v4.db";
  topomatch::testing::exec_sql(db, schema::sql_up_to(4));
  const long long kept = schema::change_log_kept;
  // A v4 log that grew past the bound (v4 had none).
  topomatch::testing::exec_sql(db, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < " +
                                       std::to_string(kept + 500) +
                                       ") INSERT INTO changes(model_id, op) SELECT i, 'put' FROM n;");
  REQUIRE(topomatch::testing::query_int(db, "SELECT count(*) FROM changes") == kept + 500);
  auto store = Store::open(db);
  REQUIRE(store);
  CHECK(topomatch::testing::query_int(db, "PRAGMA user_version") == 5);
  CHECK(topomatch::testing::query_int(db, "SELECT count(*) FROM changes") == kept);
  CHECK(topomatch::testing::query_int(db, "SELECT min(seq) FROM changes") == 501);
  CHECK(store->last_change().value() == kept + 500);
  // New entries push the oldest out, whoever writes them.
  auto put = store->put(synthetic_model(1));
  REQUIRE(put);
  REQUIRE(store->remove(put->id));
  CHECK(topomatch::testing::query_int(db, "SELECT count(*) FROM changes") == kept);
  CHECK(topomatch::testing::query_int(db, "SELECT min(seq) FROM changes") == 503);
  CHECK(store->last_change().value() == kept + 502);
  auto latest = store->changes_since(kept + 500);
  REQUIRE(latest);
  REQUIRE(latest->size() == 2);
  CHECK_FALSE((*latest)[0].removed);
  CHECK((*latest)[1].removed);
}

TEST_CASE("listing pages by cursor: after an id, with and without a label", "[storage][store]") {
  topomatch::testing::TempDir dir;
  auto store = Store::open(dir / "pages.db");
  REQUIRE(store);
  for (std::uint32_t seed = 1; seed <= 25; ++seed)
    REQUIRE(store->put(synthetic_model(seed, seed % 2 ? std::optional<std::string>("odd") : std::nullopt)));
  std::vector<ModelId> seen;
  ModelQuery q;
  q.limit = 7;
  for (;;) {
    auto page = store->list(q);
    REQUIRE(page);
    CHECK(page->total == 25);
    for (const auto& m : page->models) seen.push_back(m.id);
    if (page->models.size() < q.limit) break;
    q.after = page->models.back().id;
  }
  REQUIRE(seen.size() == 25);
  CHECK(std::is_sorted(seen.begin(), seen.end()));
  CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
  ModelQuery odd;
  odd.label = "odd";
  odd.after = seen[10];
  auto page = store->list(odd);
  REQUIRE(page);
  CHECK(page->total == 13);
  for (const auto& m : page->models) {
    CHECK(m.id > seen[10]);
    CHECK(m.label == std::optional<std::string>("odd"));
  }
  CHECK(page->models.size() == 7);  // seeds 13, 15, ..., 25
}

TEST_CASE("collection options are counted by triggers through puts, rewrites and deletes", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "heads.db";
  auto store = Store::open(db);
  REQUIRE(store);
  std::vector<ModelId> ids;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) ids.push_back(store->put(synthetic_model(seed)).value().id);
  NewModel eight = synthetic_model(40);
  eight.topo = topomatch::storage::testing::synthetic_descriptor(40, 5, 3, 8);
  ids.push_back(store->put(eight).value().id);
  auto c = store->collection_options();
  REQUIRE(c);
  REQUIRE(c->has_value());
  CHECK((*c)->models == 5);
  CHECK((*c)->others == 1);
  // A rewrite (reindex) to the majority's options moves the model between groups.
  NewModel twenty = synthetic_model(40);
  REQUIRE(store->replace_descriptors(ids.back(), twenty));
  c = store->collection_options();
  CHECK((*c)->models == 6);
  CHECK((*c)->others == 0);
  REQUIRE(store->remove(ids[0]));
  REQUIRE(store->remove(ids[1]));
  c = store->collection_options();
  CHECK((*c)->models == 4);
  CHECK(topomatch::testing::query_int(db, "SELECT sum(models) FROM descriptor_heads WHERE method = 'topo'") == 4);
  for (std::size_t i = 2; i < ids.size(); ++i) REQUIRE(store->remove(ids[i]));
  c = store->collection_options();
  CHECK_FALSE(c->has_value());
  CHECK(topomatch::testing::query_int(db, "SELECT count(*) FROM descriptor_heads") == 0);
}
