#include "topomatch/index/index.hpp"

#include "sqlite_inspect.hpp"
#include "storage_fixtures.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace topomatch;
using namespace topomatch::index;
using topomatch::storage::testing::synthetic_model;

namespace {

bool ranks(const Index& index, ModelId query, ModelId wanted) {
  SearchOptions o;
  o.method = Method::paper;
  o.rank.k = 0;
  auto hits = index.search_similar(query, o);
  REQUIRE(hits);
  return std::any_of(hits->begin(), hits->end(), [&](const SnapshotHit& h) { return h.id == wanted; });
}

}  // namespace

TEST_CASE("follow: a second process's ingests and deletes reach this index", "[storage][index][follow]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "shared.db";
  auto serving = Index::open(db);
  REQUIRE(serving);
  auto other = Index::open(db);  // another process: its own connections
  REQUIRE(other);
  std::vector<ModelId> ids;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    auto put = other->put(synthetic_model(seed));
    REQUIRE(put);
    ids.push_back(put->record.id);
  }
  CHECK(serving->size() == 0);
  auto applied = serving->follow();
  REQUIRE(applied);
  CHECK(*applied == 4);
  CHECK(serving->size() == 4);
  CHECK(ranks(*serving, ids[0], ids[3]));
  // Nothing new: nothing applied, and no reading of the log.
  CHECK(serving->follow().value() == 0);

  // A takedown through the other process, and one through a bare Store (the
  // `topomatch remove` command).
  REQUIRE(other->remove(ids[3]));
  {
    auto store = Store::open(db);
    REQUIRE(store);
    REQUIRE(store->remove(ids[2]));
  }
  REQUIRE(serving->follow());
  CHECK(serving->size() == 2);
  CHECK_FALSE(ranks(*serving, ids[0], ids[3]));
  CHECK_FALSE(ranks(*serving, ids[0], ids[2]));
  auto similar = serving->search_similar(ids[3]);
  REQUIRE_FALSE(similar);
  CHECK(similar.error().code == ErrorCode::not_found);

  // Its own writes are not disturbed by following, and a put then delete of
  // one id between two follows leaves it out.
  auto own = serving->put(synthetic_model(20));
  REQUIRE(own);
  auto brief = other->put(synthetic_model(21));
  REQUIRE(brief);
  REQUIRE(other->remove(brief->record.id));
  REQUIRE(serving->follow());
  CHECK(serving->size() == 3);
  CHECK(ranks(*serving, ids[0], own->record.id));
  CHECK_FALSE(ranks(*serving, ids[0], brief->record.id));
}

TEST_CASE("follow: an index further behind than the change log reaches reloads, and stays right", "[storage][index][follow]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "behind.db";
  auto serving = Index::open(db);
  REQUIRE(serving);
  std::vector<ModelId> ids;
  {
    auto other = Store::open(db);
    REQUIRE(other);
    for (std::uint32_t seed = 1; seed <= 6; ++seed) ids.push_back(other->put(synthetic_model(seed)).value().id);
    REQUIRE(other->remove(ids[1]));
  }
  // As if the bound had dropped the entries the serving index has not read.
  const auto last = topomatch::testing::query_int(db, "SELECT max(seq) FROM changes");
  topomatch::testing::exec_sql(db, "DELETE FROM changes WHERE seq < " + std::to_string(last));
  auto applied = serving->follow();
  REQUIRE(applied);
  CHECK(serving->reloads() == 1);
  CHECK(serving->size() == 5);
  CHECK_FALSE(serving->snapshot()->find(ids[1]).has_value());
  CHECK(ranks(*serving, ids[0], ids[5]));
  CHECK_FALSE(ranks(*serving, ids[0], ids[1]));
  // Following goes on from there as usual: no second reload.
  {
    auto other = Store::open(db);
    REQUIRE(other);
    REQUIRE(other->remove(ids[5]));
  }
  REQUIRE(serving->follow());
  CHECK(serving->reloads() == 1);
  CHECK(serving->size() == 4);
  CHECK_FALSE(ranks(*serving, ids[0], ids[5]));
}
