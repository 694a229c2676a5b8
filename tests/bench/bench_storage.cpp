// Storage speed: start-up load of the ranking snapshot from 100,000
// stored descriptors, snapshot memory per model at 20 topological points, and
// durable put() throughput. Ingest throughput on real meshes needs the CLI:
// tests/bench/ingest_throughput.sh.
#include "topomatch/base/sha256.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/storage/blob.hpp"
#include "topomatch/storage/schema.hpp"
#include "topomatch/index/snapshot.hpp"
#include "topomatch/storage/store.hpp"

#include <benchmark/benchmark.h>
#include <sqlite3.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace st = topomatch::storage;
namespace ix = topomatch::index;
using namespace topomatch;

/// A descriptor of `points` points (12 maxima : 8 saddles at 20) with random
/// values in range, like an extracted one.
Descriptor random_descriptor(std::mt19937& rng, int points, int bands = 20) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Descriptor d;
  d.options.bands = bands;
  d.mesh.vertices = 5000;
  d.mesh.faces = 9996;
  for (int i = 0; i < points; ++i) {
    TopoPoint p;
    p.kind = i < points * 3 / 5 ? PointKind::maximum : PointKind::saddle;
    p.vertex = static_cast<std::uint32_t>(rng() % 5000);
    p.position = {unit(rng), unit(rng), unit(rng)};
    p.g_norm = unit(rng);
    for (int b = 0; b < bands; ++b) p.curvature.push_back(unit(rng));
    d.points.push_back(std::move(p));
  }
  return d;
}

D2Descriptor random_d2(std::mt19937& rng) {
  D2Descriptor h;
  for (int i = 0; i < 64; ++i) h.histogram.push_back(static_cast<float>(rng() % 1000) / 64000.0f);
  return h;
}

st::StoreOptions read_only() {
  st::StoreOptions o;
  o.read_only = true;
  o.create = false;
  return o;
}

void check(int rc, sqlite3* db, const char* what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) {
    throw std::runtime_error(std::string(what) + ": " + sqlite3_errmsg(db));
  }
}

/// A database of `count` models built with bulk SQL in one transaction (a
/// durable put() per model would take minutes): the same rows put() writes.
fs::path synthesized_db(std::size_t count) {
  const fs::path path = fs::temp_directory_path() / ("topomatch_bench_storage_" + std::to_string(count) + ".db");
  if (fs::exists(path)) {
    auto store = st::Store::open(path, read_only());
    if (store && store->count().value_or(0) == count) return path;
  }
  fs::remove(path);
  fs::remove(path.string() + "-wal");
  fs::remove(path.string() + "-shm");
  { auto created = st::Store::open(path); }
  sqlite3* db = nullptr;
  check(sqlite3_open(path.c_str(), &db), db, "open");
  check(sqlite3_exec(db, "PRAGMA synchronous = OFF; BEGIN", nullptr, nullptr, nullptr), db, "begin");
  sqlite3_stmt* model = nullptr;
  sqlite3_stmt* desc = nullptr;
  sqlite3_stmt* ranking = nullptr;
  check(sqlite3_prepare_v2(db,
                           "INSERT INTO models(id, name, label, format, sha256, vertices, faces, report) "
                           "VALUES(?1, ?2, ?3, 'off', ?4, 5000, 9996, ?5)",
                           -1, &model, nullptr),
        db, "prepare");
  check(sqlite3_prepare_v2(db, "INSERT INTO descriptors(model_id, method, format_version, blob) VALUES(?1, ?2, 1, ?3)",
                           -1, &desc, nullptr),
        db, "prepare");
  check(sqlite3_prepare_v2(db, "INSERT INTO ranking(model_id, format_version, signature, d2) VALUES(?1, 1, ?2, ?3)",
                           -1, &ranking, nullptr),
        db, "prepare");
  std::mt19937 rng(1);
  const std::string report = st::encode_mesh_report(MeshReport{});
  for (std::size_t i = 1; i <= count; ++i) {
    const Descriptor d = random_descriptor(rng, 20);
    const std::string name = "model_" + std::to_string(i) + ".off";
    const std::string label = "class_" + std::to_string(i % 50);
    const std::string sha = sha256_hex(std::as_bytes(std::span(name.data(), name.size())));
    sqlite3_bind_int64(model, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_text(model, 2, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(model, 3, label.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(model, 4, sha.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_blob(model, 5, report.data(), static_cast<int>(report.size()), SQLITE_STATIC);
    check(sqlite3_step(model), db, "insert model");
    sqlite3_reset(model);
    const std::string d2 = st::encode_d2(random_d2(rng));
    const std::string sig = st::encode_signature(signature(d));
    const std::pair<const char*, std::string> rows[] = {{"topo", st::encode_descriptor(d)}, {"d2", d2}};
    for (const auto& [method, blob] : rows) {
      sqlite3_bind_int64(desc, 1, static_cast<sqlite3_int64>(i));
      sqlite3_bind_text(desc, 2, method, -1, SQLITE_STATIC);
      sqlite3_bind_blob(desc, 3, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
      check(sqlite3_step(desc), db, "insert descriptor");
      sqlite3_reset(desc);
    }
    sqlite3_bind_int64(ranking, 1, static_cast<sqlite3_int64>(i));
    sqlite3_bind_blob(ranking, 2, sig.data(), static_cast<int>(sig.size()), SQLITE_STATIC);
    sqlite3_bind_blob(ranking, 3, d2.data(), static_cast<int>(d2.size()), SQLITE_STATIC);
    check(sqlite3_step(ranking), db, "insert ranking");
    sqlite3_reset(ranking);
  }
  sqlite3_finalize(model);
  sqlite3_finalize(desc);
  sqlite3_finalize(ranking);
  check(sqlite3_exec(db, "COMMIT; PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr), db, "commit");
  sqlite3_close(db);
  return path;
}

/// Start-up: open the database and load the snapshot of every model (target < 1 s at 100,000).
void BM_snapshot_load(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  const fs::path path = synthesized_db(count);
  std::size_t loaded = 0, bytes = 0;
  for (auto _ : state) {
    auto store = st::Store::open(path, read_only());
    if (!store) {
      state.SkipWithError(store.error().message.c_str());
      return;
    }
    auto snap = ix::Snapshot::load(*store);
    if (!snap) {
      state.SkipWithError(snap.error().message.c_str());
      return;
    }
    loaded = snap->size();
    bytes = snap->data()->memory_bytes();
    benchmark::DoNotOptimize(loaded);
  }
  state.counters["models"] = static_cast<double>(loaded);
  state.counters["snapshot_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["bytes_per_model"] = static_cast<double>(bytes) / static_cast<double>(loaded);
}
BENCHMARK(BM_snapshot_load)->Arg(100'000)->Unit(benchmark::kMillisecond)->Iterations(1);

/// Memory the snapshot holds per model at N points (names like "model_123.off",
/// a label, 20 bands, a 64-bin D2 histogram); target < 4 KB at 20 points.
void BM_snapshot_memory(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0));
  std::mt19937 rng(2);
  std::vector<ix::SnapshotEntry> entries;
  for (st::ModelId id = 1; id <= 2000; ++id) {
    entries.push_back({id, "model_" + std::to_string(id) + ".off", "class_" + std::to_string(id % 50),
                       signature(random_descriptor(rng, points)), random_d2(rng)});
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    ix::Snapshot snap;
    snap.insert(entries);
    bytes = snap.data()->memory_bytes();
  }
  state.counters["bytes_per_model"] = static_cast<double>(bytes) / static_cast<double>(entries.size());
}
BENCHMARK(BM_snapshot_memory)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

/// One durable put() (transaction, fsync) of a model with 20 points and 100 KB of mesh bytes.
void BM_put(benchmark::State& state) {
  const fs::path path = fs::temp_directory_path() / "topomatch_bench_put.db";
  fs::remove(path);
  fs::remove(path.string() + "-wal");
  fs::remove(path.string() + "-shm");
  auto store = st::Store::open(path);
  if (!store) {
    state.SkipWithError(store.error().message.c_str());
    return;
  }
  std::mt19937 rng(3);
  std::uint64_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    st::NewModel m;
    m.name = "m.off";
    m.mesh_bytes = std::string(100'000, 'x') + std::to_string(n++);
    m.sha256 = sha256_hex(std::as_bytes(std::span(m.mesh_bytes.data(), m.mesh_bytes.size())));
    m.topo = random_descriptor(rng, 20);
    m.report = m.topo.mesh;
    m.d2 = random_d2(rng);
    state.ResumeTiming();
    auto put = store->put(m);
    if (!put) {
      state.SkipWithError(put.error().message.c_str());
      return;
    }
  }
}
// Real time is the figure: the fsync of each commit is waiting, not CPU.
BENCHMARK(BM_put)->Unit(benchmark::kMillisecond)->Iterations(200)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
