#include "topomatch/index/snapshot.hpp"

#include "sqlite_inspect.hpp"
#include "storage_fixtures.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <thread>

using namespace topomatch;
using namespace topomatch::storage;
using topomatch::storage::testing::synthetic_descriptor;
using topomatch::storage::testing::synthetic_model;

namespace {

QueryDescriptors query_of(Signature signature, std::optional<D2Descriptor> d2) {
  QueryDescriptors q;
  q.paper = std::move(signature);
  q.d2 = std::move(d2);
  return q;
}

SnapshotEntry entry(ModelId id, std::uint32_t seed, std::optional<std::string> label = std::nullopt) {
  return snapshot_entry(id, synthetic_model(seed, std::move(label)));
}

SearchOptions options(Method method, std::size_t k, bool exclude_self = true) {
  SearchOptions o;
  o.method = method;
  o.rank.k = k;
  o.exclude_self = exclude_self;
  return o;
}

/// Overwrites the stored signatures of `ids` with bytes no decoder accepts.
void corrupt_signatures(const std::filesystem::path& db, const std::vector<ModelId>& ids) {
  for (const ModelId id : ids)
    topomatch::testing::exec_sql(db, "UPDATE ranking SET signature = x'00ff' WHERE model_id = " + std::to_string(id));
}

std::vector<ModelId> ids_of(const std::vector<SnapshotHit>& hits) {
  std::vector<ModelId> out;
  for (const auto& h : hits) out.push_back(h.id);
  return out;
}

/// Both snapshots rank a synthetic query (the paper method, top k; 0: all) alike.
void check_same_ranking(const Snapshot& loaded, const Snapshot& direct, std::uint32_t seed, std::size_t k) {
  const Signature query = signature(synthetic_descriptor(seed));
  auto a = loaded.search(query_of(query, std::nullopt), options(Method::paper, k));
  auto b = direct.search(query_of(query, std::nullopt), options(Method::paper, k));
  REQUIRE(a);
  REQUIRE(b);
  CHECK(ids_of(*a) == ids_of(*b));
}

}  // namespace

TEST_CASE("insert keeps rows sorted by id and replaces equal ids", "[storage][snapshot]") {
  Snapshot snap;
  CHECK(snap.size() == 0);
  snap.insert({entry(5, 5), entry(2, 2), entry(9, 9)});
  snap.insert(entry(7, 7, "cat"));
  auto data = snap.data();
  CHECK(data->ids() == std::vector<ModelId>{2, 5, 7, 9});
  REQUIRE(data->find(7));
  CHECK(data->find(7)->row == 2);
  CHECK(data->find(7)->label() == std::optional<std::string>("cat"));
  CHECK_FALSE(data->find(3).has_value());
  CHECK(data->with_d2 == 4);
  CHECK(data->segments.front()->d2.rows == std::vector<std::uint32_t>{0, 1, 2, 3});

  SnapshotEntry replaced = entry(5, 50, "dog");
  replaced.d2.reset();
  snap.insert(std::move(replaced));
  auto after = snap.data();
  CHECK(after->ids() == std::vector<ModelId>{2, 5, 7, 9});
  CHECK(after->find(5)->label() == std::optional<std::string>("dog"));
  CHECK(after->find(5)->d2() == nullptr);
  CHECK(after->segments.front()->d2.rows == std::vector<std::uint32_t>{0, 2, 3});
  // The pointer taken before the change still shows the old contents.
  CHECK(data->find(5)->label() == std::nullopt);
  CHECK(data->with_d2 == 4);
}

TEST_CASE("a change copies only the segment it touches", "[storage][snapshot]") {
  Snapshot snap;
  std::vector<SnapshotEntry> many;
  const std::size_t n = 3 * snapshot_segment_models + 10;
  for (std::size_t i = 1; i <= n; ++i) many.push_back(entry(static_cast<ModelId>(2 * i), static_cast<std::uint32_t>(i)));
  snap.insert(std::move(many));
  const auto before = snap.data();
  REQUIRE(before->size() == n);
  REQUIRE(before->segments.size() == 4);
  // A new id past the end goes into the last segment; the others are shared.
  snap.insert(entry(static_cast<ModelId>(2 * n + 2), 7));
  auto after = snap.data();
  CHECK(after->size() == n + 1);
  for (std::size_t s = 0; s + 1 < before->segments.size(); ++s) CHECK(after->segments[s] == before->segments[s]);
  CHECK(after->segments.back() != before->segments.back());
  // An id between two stored ones lands in the segment covering it, in order.
  snap.insert(entry(3, 3));
  after = snap.data();
  // The full first segment splits in two; the next one is still shared.
  REQUIRE(after->segments.size() == 5);
  CHECK(after->segments[0] != before->segments[0]);
  CHECK(after->segments[2] == before->segments[1]);
  const auto ids = after->ids();
  CHECK(std::is_sorted(ids.begin(), ids.end()));
  CHECK(after->find(3).has_value());
  // A segment grown past its size splits, and erasing empties and drops segments.
  std::vector<SnapshotEntry> odd;
  for (std::size_t i = 0; i < snapshot_segment_models; ++i)
    odd.push_back(entry(static_cast<ModelId>(2 * i + 5), static_cast<std::uint32_t>(i)));
  snap.insert(std::move(odd));
  after = snap.data();
  for (const auto& seg : after->segments) CHECK(seg->size() <= snapshot_segment_models);
  CHECK(after->size() == n + 2 + snapshot_segment_models);
  for (const ModelId id : after->ids()) snap.erase(id);
  CHECK(snap.data()->segments.empty());
  CHECK(snap.size() == 0);
}

TEST_CASE("ranking over many segments equals ranking them as one list", "[storage][snapshot]") {
  Snapshot snap;
  std::vector<SnapshotEntry> many;
  std::vector<Signature> all;
  for (std::uint32_t i = 1; i <= 2 * snapshot_segment_models + 5; ++i) {
    many.push_back(entry(i, i % 97));  // repeated signatures: ties, broken by ascending id
    all.push_back(many.back().signature);
  }
  snap.insert(std::move(many));
  const Signature query = signature(synthetic_descriptor(13));
  auto hits = snap.search(query_of(query, std::nullopt), options(Method::paper, 25));
  REQUIRE(hits);
  RankOptions whole;
  whole.k = 25;
  whole.threads = 1;
  const auto expected = rank(query, all, whole);
  REQUIRE(hits->size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK((*hits)[i].id == static_cast<ModelId>(expected[i].index + 1));
    CHECK((*hits)[i].score == expected[i].score);
  }
}

TEST_CASE("erase removes one model", "[storage][snapshot]") {
  Snapshot snap;
  snap.insert({entry(1, 1), entry(2, 2), entry(3, 3)});
  CHECK(snap.erase(2));
  CHECK_FALSE(snap.erase(2));
  auto data = snap.data();
  CHECK(data->ids() == std::vector<ModelId>{1, 3});
  CHECK(data->size() == 2);
  CHECK(data->segments.front()->d2.rows == std::vector<std::uint32_t>{0, 1});
}

TEST_CASE("search ranks with core's rank() and maps back to ids", "[storage][snapshot]") {
  Snapshot snap;
  for (ModelId id = 10; id < 20; ++id) snap.insert(entry(id, static_cast<std::uint32_t>(id)));
  const NewModel query = synthetic_model(14);
  auto hits = snap.search(query_of(signature(query.topo), query.d2), options(Method::paper, 3));
  REQUIRE(hits);
  REQUIRE(hits->size() == 3);
  CHECK(hits->front().id == 14);
  CHECK(hits->front().score == Approx(1.0));
  CHECK(hits->front().name == query.name);
  for (std::size_t i = 1; i < hits->size(); ++i) CHECK((*hits)[i - 1].score >= (*hits)[i].score);

  auto d2_hits = snap.search(query_of(signature(query.topo), query.d2), options(Method::d2, 0));
  REQUIRE(d2_hits);
  CHECK(d2_hits->size() == 10);
  CHECK(d2_hits->front().id == 14);

  auto no_d2 = snap.search(query_of(signature(query.topo), std::nullopt), options(Method::d2, 10));
  REQUIRE(!no_d2);
  CHECK(no_d2.error().code == ErrorCode::bad_parameter);

  auto wrong_bands = snap.search(query_of(signature(synthetic_descriptor(1, 2, 2, 8)), std::nullopt), options(Method::paper, 10));
  REQUIRE(!wrong_bands);
  CHECK(wrong_bands.error().code == ErrorCode::bad_parameter);

  // Half-way through a reindex to 8 bands: each query ranks against its own kind.
  snap.insert({30, "eight.off", std::nullopt, signature(synthetic_descriptor(30, 3, 2, 8)), std::nullopt, std::nullopt, std::nullopt});
  auto eight = snap.search(query_of(signature(synthetic_descriptor(30, 3, 2, 8)), std::nullopt), options(Method::paper, 0));
  REQUIRE(eight);
  REQUIRE(eight->size() == 1);
  CHECK(eight->front().id == 30);
  auto twenty = snap.search(query_of(signature(query.topo), std::nullopt), options(Method::paper, 0));
  REQUIRE(twenty);
  CHECK(twenty->size() == 10);
  auto short_d2 = snap.search(query_of(signature(query.topo), topomatch::storage::testing::synthetic_d2(1, 16)),
                              options(Method::d2, 0));
  REQUIRE(short_d2);
  CHECK(short_d2->empty());
}

TEST_CASE("search_similar ranks a stored model against the others", "[storage][snapshot]") {
  Snapshot snap;
  for (ModelId id = 1; id <= 6; ++id) snap.insert(entry(id, static_cast<std::uint32_t>(id)));
  auto hits = snap.search_similar(3, options(Method::paper, 5));
  REQUIRE(hits);
  CHECK(hits->size() == 5);
  for (ModelId id : ids_of(*hits)) CHECK(id != 3);

  auto with_self = snap.search_similar(3, options(Method::paper, 2, false));
  REQUIRE(with_self);
  CHECK(with_self->front().id == 3);

  CHECK(snap.search_similar(99).error().code == ErrorCode::not_found);
  SnapshotEntry without = entry(7, 7);
  without.d2.reset();
  snap.insert(std::move(without));
  CHECK(snap.search_similar(7, options(Method::d2, 10)).error().code == ErrorCode::not_found);
}

TEST_CASE("load reads every stored model and skips corrupt ones", "[storage][snapshot]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  std::vector<ModelId> ids;
  {
    auto store = Store::open(path);
    REQUIRE(store);
    for (std::uint32_t i = 0; i < 12; ++i) ids.push_back(store->put(synthetic_model(i, "c" + std::to_string(i % 2))).value().id);
  }
  corrupt_signatures(path, {ids[4]});
  auto store = Store::open(path);
  REQUIRE(store);
  auto snap = Snapshot::load(*store);
  REQUIRE(snap);
  auto data = snap->data();
  CHECK(data->size() == 11);
  CHECK(data->corrupt == std::vector<ModelId>{ids[4]});
  CHECK_FALSE(data->find(ids[4]).has_value());
  CHECK(data->find(ids[0])->label() == std::optional<std::string>("c0"));
  CHECK(data->find(ids[1])->name() == "model_1.off");
  CHECK(data->with_d2 == 11);
  // What was loaded ranks like what was inserted directly.
  Snapshot direct;
  for (std::uint32_t i = 0; i < 12; ++i) {
    if (i != 4) direct.insert(entry(ids[i], i));
  }
  check_same_ranking(*snap, direct, 7, 0);
  CHECK(data->memory_bytes() > 11 * sizeof(Signature));
}

TEST_CASE("load over several segments: every model once, in id order, corrupt rows listed", "[storage][snapshot]") {
  // More than two segments' worth, so that the rows are decoded by several
  // threads and put back together in order.
  topomatch::testing::TempDir dir;
  const auto path = dir / "many.db";
  constexpr std::uint32_t n = 2 * static_cast<std::uint32_t>(snapshot_segment_models) + 300;
  std::vector<ModelId> ids;
  {
    auto store = Store::open(path);
    REQUIRE(store);
    std::vector<NewModel> models;
    for (std::uint32_t i = 0; i < n; ++i) models.push_back(synthetic_model(i, "c" + std::to_string(i % 7)));
    auto put = store->put_all(models);
    REQUIRE(put);
    for (const auto& r : *put) ids.push_back(r.id);
  }
  const std::vector<ModelId> bad{ids[5], ids[snapshot_segment_models + 17], ids[n - 1]};
  corrupt_signatures(path, bad);
  auto store = Store::open(path);
  REQUIRE(store);
  auto snap = Snapshot::load(*store);
  REQUIRE(snap);
  const auto data = snap->data();
  CHECK(data->corrupt == bad);
  std::vector<ModelId> want;
  for (const ModelId id : ids)
    if (std::find(bad.begin(), bad.end(), id) == bad.end()) want.push_back(id);
  CHECK(data->ids() == want);
  CHECK(data->segments.size() == 3);
  for (const auto& seg : data->segments) CHECK(seg->size() <= snapshot_segment_models);
  CHECK(data->with_d2 == want.size());
  const auto ref = data->find(ids[snapshot_segment_models + 18]);
  REQUIRE(ref);
  CHECK(ref->name() == "model_" + std::to_string(snapshot_segment_models + 18) + ".off");
  CHECK(ref->label() == std::optional<std::string>("c" + std::to_string((snapshot_segment_models + 18) % 7)));
  // Ranks like the same models inserted directly.
  Snapshot direct;
  std::vector<SnapshotEntry> entries;
  for (std::uint32_t i = 0; i < n; ++i)
    if (std::find(bad.begin(), bad.end(), ids[i]) == bad.end()) entries.push_back(entry(ids[i], i));
  direct.insert(std::move(entries));
  check_same_ranking(*snap, direct, 11, 50);
}

TEST_CASE("readers see whole models while a writer inserts and erases", "[storage][snapshot][concurrency]") {
  Snapshot snap;
  std::atomic<bool> done{false};
  std::atomic<int> torn{0};
  std::thread writer([&] {
    for (ModelId id = 1; id <= 300; ++id) {
      snap.insert(entry(id, static_cast<std::uint32_t>(id)));
      if (id % 3 == 0) snap.erase(id - 1);
    }
    done = true;
  });
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r) {
    readers.emplace_back([&] {
      const Signature query = signature(synthetic_descriptor(11));
      while (!done) {
        auto data = snap.data();
        const std::size_t n = data->size();
        const auto ids = data->ids();
        if (ids.size() != n || data->with_d2 != n || !std::is_sorted(ids.begin(), ids.end())) ++torn;
        data->for_each([&](const SnapshotRef& ref) {
          if (ref.name() != "model_" + std::to_string(ref.id()) + ".off") ++torn;
        });
        auto hits = snap.search(query_of(query, std::nullopt), options(Method::paper, 5));
        if (!hits) ++torn;
      }
    });
  }
  writer.join();
  for (auto& t : readers) t.join();
  CHECK(torn == 0);
  CHECK(snap.size() == 200);
}
