#include "topomatch/storage/store.hpp"

#include "sqlite_inspect.hpp"
#include "storage_fixtures.hpp"
#include "test_support.hpp"
#include "topomatch/storage/blob.hpp"
#include "topomatch/storage/schema.hpp"

#include <catch2/catch.hpp>
#include <sqlite3.h>

#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <set>
#include <thread>

using namespace topomatch;
using namespace topomatch::storage;
using topomatch::storage::testing::synthetic_model;

namespace {

/// A NewModel carrying only a topo descriptor, for replace_descriptors.
NewModel with_topo(const Descriptor& topo) {
  NewModel m;
  m.topo = topo;
  return m;
}

Store open_or_fail(const std::filesystem::path& path, const StoreOptions& options = {}) {
  auto s = Store::open(path, options);
  if (!s) FAIL("open: " << s.error().message);
  return std::move(*s);
}

/// Runs SQL on the file with the plain C API, outside the Store.
void raw_sql(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.string().c_str(), &db) == SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  const std::string text = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(db);
  INFO(text);
  REQUIRE(rc == SQLITE_OK);
}

std::string hex_blob(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out = "x'";
  for (unsigned char c : bytes) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out + "'";
}

}  // namespace

TEST_CASE("put, get, descriptors and mesh bytes round-trip", "[storage][store]") {
  topomatch::testing::TempDir dir;
  Store store = open_or_fail(dir / "models.db");
  const NewModel m = synthetic_model(1, "cat");
  auto put = store.put(m);
  REQUIRE(put);
  CHECK_FALSE(put->existed);

  auto got = store.get(put->id);
  REQUIRE(got);
  CHECK(got->id == put->id);
  CHECK(got->name == m.name);
  CHECK(got->label == std::optional<std::string>("cat"));
  CHECK(got->metadata == m.metadata);
  CHECK(got->sha256 == m.sha256);
  CHECK(got->vertices == m.report.vertices);
  CHECK(got->faces == m.report.faces);
  CHECK(got->report.warnings == m.report.warnings);
  CHECK(got->has_mesh);
  CHECK(got->created.size() == 24);  // 2026-12-14T17:30:00.123Z
  CHECK(got->created.back() == 'Z');

  auto d = store.descriptor(put->id);
  REQUIRE(d);
  CHECK(encode_descriptor(*d) == encode_descriptor(m.topo));
  const auto h = topomatch::testing::stored_d2(dir / "models.db", put->id);
  REQUIRE(h.has_value());
  CHECK(h->histogram == m.d2->histogram);
  auto bytes = store.mesh_bytes(put->id);
  REQUIRE(bytes);
  CHECK(bytes->value() == m.mesh_bytes);

  auto infos = store.descriptors(put->id);
  REQUIRE(infos);
  std::vector<std::string> methods;
  for (const auto& i : *infos) methods.push_back(i.method);
  CHECK(methods == std::vector<std::string>{"d2", "topo"});
  for (const auto& i : *infos) {
    CHECK(i.format_version == (i.method == "topo" ? Descriptor::current_format_version : D2Descriptor::current_format_version));
    CHECK(i.bytes > 0);
  }
}

TEST_CASE("identical bytes return the existing model", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  const NewModel m = synthetic_model(2, "dog");
  auto first = store.put(m);
  REQUIRE(first);
  NewModel again = m;
  again.name = "renamed.off";
  again.label = "cat";
  auto second = store.put(again);
  REQUIRE(second);
  CHECK(second->existed);
  CHECK(second->id == first->id);
  CHECK(store.count().value() == 1);
  CHECK(store.get(first->id)->name == m.name);  // the first upload's metadata is kept
  CHECK(store.find_by_sha256(m.sha256).value() == first->id);
  CHECK_FALSE(store.find_by_sha256(std::string(64, '0')).value().has_value());
}

TEST_CASE("list pages in id order and filters by label", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  std::vector<ModelId> cats;
  for (std::uint32_t i = 0; i < 25; ++i) {
    auto p = store.put(synthetic_model(i, i % 3 == 0 ? std::optional<std::string>("cat") : std::nullopt));
    REQUIRE(p);
    if (i % 3 == 0) cats.push_back(p->id);
  }
  auto page = store.list({.label = std::nullopt, .offset = 10, .limit = 10});
  REQUIRE(page);
  CHECK(page->total == 25);
  REQUIRE(page->models.size() == 10);
  for (std::size_t i = 1; i < page->models.size(); ++i) CHECK(page->models[i - 1].id < page->models[i].id);
  auto last = store.list({.label = std::nullopt, .offset = 20, .limit = 10});
  REQUIRE(last);
  CHECK(last->models.size() == 5);

  auto only_cats = store.list({.label = "cat", .offset = 0, .limit = 100});
  REQUIRE(only_cats);
  CHECK(only_cats->total == cats.size());
  std::vector<ModelId> got;
  for (const auto& s : only_cats->models) got.push_back(s.id);
  CHECK(got == cats);

  auto none = store.list({.label = "no such", .offset = 0, .limit = 5});
  REQUIRE(none);
  CHECK(none->total == 0);
  CHECK(none->models.empty());

  auto bad = store.list({.label = std::nullopt, .offset = 0, .limit = 0});
  REQUIRE(!bad);
  CHECK(bad.error().code == ErrorCode::bad_parameter);
  CHECK(!store.list({.label = std::nullopt, .offset = 0, .limit = ModelQuery::max_page_size + 1}));
}

TEST_CASE("list filters by a part of the name, case-insensitive, alone and with a label", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  // Names model_0.off .. model_24.off; every third is a cat.
  for (std::uint32_t i = 0; i < 25; ++i) {
    REQUIRE(store.put(synthetic_model(i, i % 3 == 0 ? std::optional<std::string>("cat") : std::nullopt)));
  }
  auto ones = store.list({.label = std::nullopt, .name = "L_1", .offset = 0, .limit = 100});
  REQUIRE(ones);
  std::vector<std::string> names;
  for (const auto& m : ones->models) names.push_back(m.name);
  // model_1, model_10..model_19
  CHECK(ones->total == 11);
  CHECK(names.front() == "model_1.off");
  CHECK(names.back() == "model_19.off");
  auto paged = store.list({.label = std::nullopt, .name = "l_1", .offset = 10, .limit = 5});
  REQUIRE(paged);
  CHECK(paged->total == 11);
  REQUIRE(paged->models.size() == 1);
  CHECK(paged->models[0].name == "model_19.off");

  auto cat_ones = store.list({.label = "cat", .name = "_1", .offset = 0, .limit = 100});
  REQUIRE(cat_ones);
  names.clear();
  for (const auto& m : cat_ones->models) names.push_back(m.name);
  CHECK(names == std::vector<std::string>{"model_12.off", "model_15.off", "model_18.off"});
  CHECK(cat_ones->total == 3);
  // With a cursor: the ids after model_12's (13), the total still of the whole filter.
  auto later = store.list({.label = std::nullopt, .name = "l_1", .offset = 0, .after = 13, .limit = 100});
  REQUIRE(later);
  CHECK(later->models.size() == 7);
  CHECK(later->models.front().name == "model_13.off");
  CHECK(later->total == 11);
  // '%' and '_' are plain characters, not LIKE patterns.
  auto percent = store.list({.label = std::nullopt, .name = "%", .offset = 0, .limit = 100});
  REQUIRE(percent);
  CHECK(percent->total == 0);
}

TEST_CASE("labels counts the models of each label, the unlabelled last", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  CHECK(store.labels().value().empty());
  for (std::uint32_t i = 0; i < 10; ++i) {
    std::optional<std::string> label;
    if (i % 3 == 1) label = "zebra";
    if (i % 3 == 2) label = "cat";
    REQUIRE(store.put(synthetic_model(i, label)));
  }
  auto labels = store.labels();
  REQUIRE(labels);
  REQUIRE(labels->size() == 3);
  CHECK((*labels)[0].label == "cat");
  CHECK((*labels)[0].models == 3);
  CHECK((*labels)[1].label == "zebra");
  CHECK((*labels)[1].models == 3);
  CHECK_FALSE((*labels)[2].label.has_value());
  CHECK((*labels)[2].models == 4);
}

TEST_CASE("remove deletes the model and cascades to descriptors and mesh", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  ModelId id = 0;
  {
    Store store = open_or_fail(path);
    id = store.put(synthetic_model(3)).value().id;
    REQUIRE(store.put(synthetic_model(4)));
    REQUIRE(store.remove(id));
    auto again = store.remove(id);
    REQUIRE(!again);
    CHECK(again.error().code == ErrorCode::not_found);
    CHECK(store.get(id).error().code == ErrorCode::not_found);
    CHECK(store.descriptor(id).error().code == ErrorCode::not_found);
    CHECK(store.mesh_bytes(id).error().code == ErrorCode::not_found);
    CHECK(store.count().value() == 1);
  }
  // No orphan rows stay behind (foreign keys with ON DELETE CASCADE are on).
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.string().c_str(), &db) == SQLITE_OK);
  for (const char* sql : {"SELECT count(*) FROM descriptors WHERE model_id NOT IN (SELECT id FROM models)",
                          "SELECT count(*) FROM meshes WHERE model_id NOT IN (SELECT id FROM models)"}) {
    sqlite3_stmt* st = nullptr;
    REQUIRE(sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(st) == SQLITE_ROW);
    CHECK(sqlite3_column_int(st, 0) == 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
}

TEST_CASE("a descriptor that would not read back is refused at put", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  NewModel m = synthetic_model(20);
  m.topo.points[1].g_norm = std::numeric_limits<double>::quiet_NaN();
  auto put = store.put(m);
  REQUIRE(!put);
  CHECK(put.error().code == ErrorCode::descriptor_failed);
  CHECK(store.count().value() == 0);  // the transaction rolled back
  m = synthetic_model(21);
  m.topo.points[0].curvature.pop_back();
  CHECK(store.put(m).error().code == ErrorCode::descriptor_failed);
}

TEST_CASE("ids are not reused after remove", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  const ModelId a = store.put(synthetic_model(1)).value().id;
  REQUIRE(store.remove(a));
  const ModelId b = store.put(synthetic_model(2)).value().id;
  CHECK(b > a);
}

TEST_CASE("keep_mesh = false stores no mesh bytes", "[storage][store]") {
  Store store = open_or_fail(":memory:", {.keep_mesh = false});
  const ModelId id = store.put(synthetic_model(5)).value().id;
  auto bytes = store.mesh_bytes(id);
  REQUIRE(bytes);
  CHECK_FALSE(bytes->has_value());
  CHECK_FALSE(store.get(id)->has_mesh);
}

TEST_CASE("a file store survives reopening and is in WAL mode", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  ModelId id = 0;
  {
    Store store = open_or_fail(path);
    id = store.put(synthetic_model(6, "horse")).value().id;
  }
  Store store = open_or_fail(path);
  CHECK(store.get(id)->label == std::optional<std::string>("horse"));
  CHECK(topomatch::testing::integrity_check(path) == "ok");
  CHECK(std::filesystem::exists(path.string() + "-wal"));
}

TEST_CASE("replace_descriptors swaps every descriptor of a model", "[storage][store]") {
  topomatch::testing::TempDir dir;
  Store store = open_or_fail(dir / "models.db");
  const ModelId id = store.put(synthetic_model(7)).value().id;
  Descriptor newer = topomatch::storage::testing::synthetic_descriptor(70, 2, 1);
  newer.format_version = 2;
  REQUIRE(store.replace_descriptors(id, with_topo(newer)));
  CHECK(store.descriptor(id)->points.size() == 3);
  CHECK_FALSE(topomatch::testing::stored_d2(dir / "models.db", id).has_value());
  const auto infos = store.descriptors(id).value();
  CHECK(infos.size() == 1);
  for (const auto& info : infos) CHECK(info.format_version == 2);
  CHECK(store.replace_descriptors(id + 100, with_topo(newer)).error().code == ErrorCode::not_found);
}

TEST_CASE("collection_options gives the options most stored descriptors were made with", "[storage][store]") {
  Store store = open_or_fail(":memory:");
  CHECK_FALSE(store.collection_options().value().has_value());  // nothing stored: no options to follow

  std::vector<ModelId> ids;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) ids.push_back(store.put(synthetic_model(seed)).value().id);
  auto all_default = store.collection_options().value();
  REQUIRE(all_default);
  CHECK(all_default->options.bands == 20);
  CHECK(all_default->models == 3);
  CHECK(all_default->others == 0);

  // A reindex with 30 bands that has done two of the three models so far.
  for (std::size_t i = 0; i < 2; ++i) {
    Descriptor d = topomatch::storage::testing::synthetic_descriptor(static_cast<std::uint32_t>(10 + i), 5, 3, 30);
    d.options.depth_first_check = false;
    d.options.min_branch_area = 0.002;
    REQUIRE(store.replace_descriptors(ids[i], with_topo(d)));
  }
  auto mixed = store.collection_options().value();
  REQUIRE(mixed);
  CHECK(mixed->options.bands == 30);
  CHECK(mixed->options.depth_first_check == false);
  CHECK(mixed->options.min_branch_area == 0.002);
  CHECK(mixed->models == 2);
  CHECK(mixed->others == 1);

  // A tie goes to the options of the lowest model id.
  REQUIRE(store.remove(ids[1]));
  auto tie = store.collection_options().value();
  REQUIRE(tie);
  CHECK(tie->options.bands == 30);
  CHECK(tie->models == 1);
  CHECK(tie->others == 1);
  CHECK(tie->outdated == 0);

  // A descriptor written by a build of an older format: same options, still
  // grouped with them, and counted as outdated so that serve can say so.
  Descriptor old = topomatch::storage::testing::synthetic_descriptor(20, 5, 3, 30);
  old.options.depth_first_check = false;
  old.options.min_branch_area = 0.002;
  old.format_version = Descriptor::current_format_version - 1;
  REQUIRE(store.replace_descriptors(ids[0], with_topo(old)));
  auto outdated = store.collection_options().value();
  REQUIRE(outdated);
  CHECK(outdated->options.bands == 30);
  CHECK(outdated->models == 1);
  CHECK(outdated->outdated == 1);
  // A newer build's format is not this build's either.
  Descriptor newer = old;
  newer.format_version = 999;
  REQUIRE(store.replace_descriptors(ids[0], with_topo(newer)));
  CHECK(store.collection_options().value()->outdated == 1);
}

TEST_CASE("a corrupt stored blob is corrupt_record for that model only", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  ModelId bad = 0, good = 0;
  {
    Store store = open_or_fail(path);
    bad = store.put(synthetic_model(8)).value().id;
    good = store.put(synthetic_model(9)).value().id;
  }
  raw_sql(path, "UPDATE descriptors SET blob = x'544d445401000000ffff' WHERE model_id = " + std::to_string(bad) +
                    " AND method = 'topo'; UPDATE descriptors SET blob = x'00' WHERE model_id = " +
                    std::to_string(bad) + " AND method = 'd2'; UPDATE models SET report = x'01020304' WHERE id = " +
                    std::to_string(bad));
  Store store = open_or_fail(path);
  CHECK(store.descriptor(bad).error().code == ErrorCode::corrupt_record);
  CHECK_THROWS(topomatch::testing::stored_d2(path, bad));  // the d2 blob no longer decodes
  CHECK(store.get(bad).error().code == ErrorCode::corrupt_record);
  CHECK(store.descriptor(good));
  CHECK(store.get(good));
  CHECK(store.list().value().total == 2);  // the listing does not decode blobs
}

TEST_CASE("a version 1 database is migrated on open", "[storage][store][migration]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "v1.db";
  const NewModel m = synthetic_model(10, "wolf");
  raw_sql(path, std::string(schema::v1));
  raw_sql(path, "INSERT INTO models(id, name, label, format, sha256, vertices, faces, report) VALUES(1, 'wolf0.off', "
                "'wolf', 'off', '" + m.sha256 + "', 1010, 2020, " + hex_blob(encode_mesh_report(m.report)) +
                    ");"
                    "INSERT INTO descriptors VALUES(1, 'topo', 1, " + hex_blob(encode_descriptor(m.topo)) + ");"
                    "INSERT INTO descriptors VALUES(1, 'd2', 1, " + hex_blob(encode_d2(*m.d2)) + ");");
  {
    Store store = open_or_fail(path);
    auto got = store.get(1);
    REQUIRE(got);
    CHECK(got->name == "wolf0.off");
    CHECK(got->label == std::optional<std::string>("wolf"));
    CHECK(got->metadata.empty());
    CHECK_FALSE(got->has_mesh);
    CHECK(store.descriptor(1)->points.size() == m.topo.points.size());
    // The migration derived the signature the snapshot loads.
    std::optional<std::string> sig;
    REQUIRE(store.scan_index([&](const IndexRow& r) { sig = std::string(r.signature_blob); }).value() == 1);
    REQUIRE(sig);
    auto decoded = decode_signature(*sig);
    REQUIRE(decoded);
    CHECK(decoded->maxima == signature(m.topo).maxima);
    // New rows work with the migrated schema (metadata, mesh bytes, dedup).
    CHECK(store.put(m).value().existed);
    auto fresh = store.put(synthetic_model(11));
    REQUIRE(fresh);
    CHECK(store.get(fresh->id)->has_mesh);
    CHECK(topomatch::testing::integrity_check(path) == "ok");
  }
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.string().c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(st) == SQLITE_ROW);
  CHECK(sqlite3_column_int(st, 0) == Store::schema_version);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_CASE("a newer schema or a foreign file is refused", "[storage][store][migration]") {
  topomatch::testing::TempDir dir;
  const auto newer = dir / "newer.db";
  raw_sql(newer, "CREATE TABLE t(x); PRAGMA user_version = 99;");
  auto a = Store::open(newer);
  REQUIRE(!a);
  CHECK(a.error().code == ErrorCode::database_error);
  CHECK(a.error().message.find("newer") != std::string::npos);

  const auto junk = dir / "junk.db";
  topomatch::testing::write_file(junk, std::string(8192, 'j'));
  auto b = Store::open(junk);
  REQUIRE(!b);
  CHECK(b.error().code == ErrorCode::database_error);

  auto missing = Store::open(dir / "missing.db", {.create = false});
  CHECK(!missing);
}

TEST_CASE("read_only stores read but do not write or migrate", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  { REQUIRE(open_or_fail(path).put(synthetic_model(12))); }
  Store ro = open_or_fail(path, {.read_only = true});
  CHECK(ro.count().value() == 1);
  auto w = ro.put(synthetic_model(13));
  REQUIRE(!w);
  CHECK(w.error().code == ErrorCode::database_error);

  const auto old = dir / "v1.db";
  raw_sql(old, std::string(schema::v1));
  auto r = Store::open(old, {.read_only = true});
  REQUIRE(!r);
  CHECK(r.error().message.find("migration") != std::string::npos);
}

TEST_CASE("concurrent readers and one writer: no errors, no torn reads", "[storage][store][concurrency]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  { (void)open_or_fail(path); }
  constexpr std::uint32_t models = 120;
  std::atomic<bool> done{false};
  std::atomic<int> failures{0};
  std::atomic<long> reads{0};

  std::thread writer([&] {
    auto store = Store::open(path);
    if (!store) {
      ++failures;
      done = true;
      return;
    }
    for (std::uint32_t i = 0; i < models; ++i) {
      if (!store->put(synthetic_model(i))) ++failures;
      // Delete every fifth model again so readers also race with removal.
      if (i % 5 == 4 && !store->remove(store->find_by_sha256(synthetic_model(i - 2).sha256).value().value())) {
        ++failures;
      }
    }
    done = true;
  });
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&] {
      auto store = Store::open(path);
      if (!store) {
        ++failures;
        return;
      }
      std::uint64_t last_seen = 0;
      while (!done) {
        // A scan is one read transaction: every row it shows is complete.
        std::set<ModelId> seen;
        auto n = store->scan_index([&](const IndexRow& row) {
          seen.insert(row.id);
          if (!decode_signature(row.signature_blob) || !row.d2_blob || !decode_d2(*row.d2_blob)) ++failures;
        });
        if (!n) ++failures;
        last_seen = std::max<std::uint64_t>(last_seen, seen.size());
        // Single reads of a listed model see it whole or get not_found.
        auto page = store->list({.label = std::nullopt, .offset = 0, .limit = 1000});
        if (!page) {
          ++failures;
          continue;
        }
        for (const auto& s : page->models) {
          auto d = store->descriptor(s.id);
          if (!d && d.error().code != ErrorCode::not_found) ++failures;
          if (d && d->points.size() != 8) ++failures;
        }
        ++reads;
      }
    });
  }
  writer.join();
  for (auto& t : readers) t.join();
  CHECK(failures == 0);
  CHECK(reads > 0);
  Store store = open_or_fail(path);
  CHECK(store.count().value() == models - models / 5);
  CHECK(topomatch::testing::integrity_check(path) == "ok");
}

TEST_CASE("method names", "[storage][store]") {
  CHECK(descriptor_key(Method::paper) == "topo");  // the stored key from before the spectral method
  CHECK(descriptor_key(Method::d2) == "d2");
  CHECK(descriptor_key(Method::spectral) == "spectral");
  CHECK(descriptor_key(Method::shapedna) == "shapedna");
  CHECK(method_from_name("topo") == Method::paper);
  CHECK(method_from_name("d2") == Method::d2);
  CHECK_FALSE(method_from_name("D2").has_value());
}

TEST_CASE("a database locked by another connection is database_busy, with SQLite's code", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto path = dir / "models.db";
  StoreOptions quick;
  quick.busy_timeout = std::chrono::milliseconds(50);
  Store store = open_or_fail(path, quick);
  REQUIRE(store.put(synthetic_model(30)));
  sqlite3* other = nullptr;
  REQUIRE(sqlite3_open(path.string().c_str(), &other) == SQLITE_OK);
  REQUIRE(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) == SQLITE_OK);
  auto put = store.put(synthetic_model(31));
  REQUIRE_FALSE(put);
  CHECK(put.error().code == ErrorCode::database_busy);
  CHECK(put.error().message.find("database is locked") != std::string::npos);
  CHECK(put.error().message.find("code 5") != std::string::npos);
  // Reads go on: WAL readers do not wait for the writer's lock.
  CHECK(store.count().value() == 1);
  REQUIRE(sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(other);
  CHECK(store.put(synthetic_model(31)));
}

TEST_CASE("a writable file database keeps an allocated reserve for deletes on a full disk", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "models.db";
  const std::filesystem::path reserve = db.string() + "-reserve";
  StoreOptions options;
  options.reserve_bytes = 1 << 20;
  {
    auto store = Store::open(db, options);
    REQUIRE(store);
    REQUIRE(std::filesystem::exists(reserve));
    struct stat st {};
    REQUIRE(::stat(reserve.c_str(), &st) == 0);
    CHECK(static_cast<std::uint64_t>(st.st_blocks) * 512 >= options.reserve_bytes);  // allocated, not sparse
    auto id = store->put(synthetic_model(1));
    REQUIRE(id);
    std::filesystem::remove(reserve);
    // A delete with room makes the reserve again.
    REQUIRE(store->remove(id->id));
    CHECK(std::filesystem::exists(reserve));
  }
  std::filesystem::remove(reserve);
  StoreOptions read_only = options;
  read_only.read_only = true;
  CHECK(Store::open(db, read_only));
  CHECK_FALSE(std::filesystem::exists(reserve));
  StoreOptions none = options;
  none.reserve_bytes = 0;
  CHECK(Store::open(db, none));
  CHECK_FALSE(std::filesystem::exists(reserve));
}

TEST_CASE("a corrupt negative vertex or face count reads as 0, never wrapped", "[storage][store]") {
  topomatch::testing::TempDir dir;
  const auto db = dir / "models.db";
  std::int64_t id = 0;
  {
    Store store = open_or_fail(db);
    auto put = store.put(synthetic_model(1, "dog"));
    REQUIRE(put);
    id = put->id;
  }
  topomatch::testing::exec_sql(db, "UPDATE models SET vertices = -5, faces = -7 WHERE id = " + std::to_string(id));
  Store store = open_or_fail(db);
  auto got = store.get(id);
  REQUIRE(got);
  CHECK(got->vertices == 0);
  CHECK(got->faces == 0);
}
