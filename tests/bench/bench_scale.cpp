// bench_scale: a collection of N models for measuring search at sizes nobody
// can extract here (docs/scaling.md). Not a Google Benchmark: it builds a
// database once and measures what the scale issue's goals name, printing one
// JSON object.
//
//   bench_scale --db scale.db --models 1000000 [--shared ../shared/data]
//               [--queries 200] [--candidates 256] [--m 16 --ef-construction 100]
//
// The database gets the real models of --shared (TOSCA and FAUST, extracted
// and stored as they are, labels kept) and generated creatures, then
// synthetic models made by perturbing their descriptors
// (tests/support/synthetic_collection.hpp) up to N. An existing database
// with N models is reused. Then: open with the prefilter (built the first
// time; the start-up figure is the second open, which loads it), search by
// stored id prefiltered and exhaustively, recall@10, latency, memory, and the
// cost of an ingest's index update.
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/mesh/write_mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/index/index.hpp"

#include "synthetic_collection.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <string>

using namespace topomatch;
using namespace topomatch::storage;
using namespace topomatch::index;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

namespace {

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

std::optional<NewModel> extracted(const fs::path& file, std::optional<std::string> label) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  auto a = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), mesh_format_from_name(file.extension().string()));
  if (!a) return std::nullopt;
  return new_model(file.filename().string(), std::move(bytes), *a, std::move(label), R"({"real": true})");
}

/// Real models (labels.csv of each set under `shared`) and generated ones.
std::vector<NewModel> base_models(const fs::path& shared) {
  std::vector<NewModel> out;
  if (!shared.empty()) {
    for (const char* set : {"tosca_r5k", "faust_r5k"}) {
      std::ifstream labels(shared / set / "labels.csv");
      std::string line;
      std::getline(labels, line);
      while (std::getline(labels, line)) {
        const auto comma = line.find(',');
        if (comma == std::string::npos) continue;
        auto second = line.substr(comma + 1);
        second = second.substr(0, second.find(','));
        if (auto m = extracted(shared / set / line.substr(0, comma), std::string(set) + ":" + second))
          out.push_back(std::move(*m));
      }
    }
  }
  for (int species = 0; species < 6; ++species)
    for (int pose = 0; pose < 2; ++pose) {
      ShapeOptions o;
      o.limbs = 3 + species;
      o.species = species;
      o.pose = pose;
      o.target_vertices = 3000;
      auto shape = generate_shape(o);
      if (!shape) continue;
      const std::string bytes = mesh_bytes(shape->mesh, MeshFormat::off);
      auto a = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), MeshFormat::off);
      if (a) out.push_back(new_model("creature_" + std::to_string(species) + "_" + std::to_string(pose) + ".off", bytes, *a,
                                     "creature" + std::to_string(species)));
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path db = "scale.db", shared;
  std::size_t models = 10000, queries = 200, candidates = 256, m = 0, ef_construction = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--db") db = value;
    else if (flag == "--models") models = std::stoull(value);
    else if (flag == "--shared") shared = value;
    else if (flag == "--queries") queries = std::stoull(value);
    else if (flag == "--candidates") candidates = std::stoull(value);
    else if (flag == "--m") m = std::stoull(value);
    else if (flag == "--ef-construction") ef_construction = std::stoull(value);
    else {
      std::cerr << "unknown option " << flag << "\n";
      return 2;
    }
  }
  nlohmann::json out{{"models", models}, {"db", db.string()}};

  // 1. The collection.
  {
    auto store = Store::open(db);
    if (!store) {
      std::cerr << store.error().message << "\n";
      return 1;
    }
    auto count = store->count();
    if (*count < models) {
      const auto start = Clock::now();
      std::vector<NewModel> bases;
      if (*count == 0) {
        bases = base_models(shared);
        if (!store->put_all(bases)) return 1;
      } else {
        bases = base_models({});
      }
      std::cerr << bases.size() << " base models\n";
      std::size_t have = *store->count(), made = 0;
      std::mt19937_64 rng(42);
      std::vector<NewModel> batch;
      for (std::uint64_t cls = have; have < models; ++cls) {
        const NewModel& base = bases[rng() % bases.size()];
        const std::size_t members = std::min<std::size_t>(5 + rng() % 16, models - have);
        for (std::size_t m = 0; m < members; ++m, ++have) batch.push_back(topomatch::testing::synthetic_scale_model(base, cls, m));
        if (batch.size() >= 2000 || have >= models) {
          if (auto put = store->put_all(batch); !put) {
            std::cerr << put.error().message << "\n";
            return 1;
          }
          made += batch.size();
          batch.clear();
          std::cerr << "\r" << have << " models" << std::flush;
        }
      }
      std::cerr << "\n";
      out["write_s"] = ms_since(start) / 1000.0;
      out["synthetic"] = made;
    }
  }
  out["db_bytes"] = fs::file_size(db);

  // 2. Open twice: the first builds the prefilter (or reconciles it), the second is start-up.
  IndexOptions options;
  options.prefilter = PrefilterOptions{};
  options.prefilter->candidates = candidates;
  if (m) options.prefilter->m = m;
  if (ef_construction) options.prefilter->ef_construction = ef_construction;
  {
    const auto start = Clock::now();
    auto first = Index::open(db, options);
    if (!first) {
      std::cerr << db.string() << ": " << first.error().message << "\n";
      return 1;
    }
    out["first_open_s"] = ms_since(start) / 1000.0;
    out["prefilter_built"] = first->prefilter_report().built;
    out["prefilter_build_s"] = first->prefilter_report().seconds;
  }
  const double rss_before = rss_mb();
  const auto start = Clock::now();
  auto index = Index::open(db, options);
  if (!index) {
    std::cerr << db.string() << ": " << index.error().message << "\n";
    return 1;
  }
  out["startup_s"] = ms_since(start) / 1000.0;
  out["rss_mb"] = rss_mb();
  out["rss_before_open_mb"] = rss_before;
  out["snapshot_mb"] = static_cast<double>(index->snapshot()->memory_bytes()) / 1e6;
  out["prefilter_mb"] = static_cast<double>(index->prefilter()->memory_bytes()) / 1e6;
  out["prefilter_file_bytes"] = fs::file_size(prefilter_file_for(db));
  out["models_loaded"] = index->size();

  // 3. Searches by stored id: the real models first (their own neighbours
  // are real), then random synthetic ones.
  const auto data = index->snapshot();
  std::vector<ModelId> ids = data->ids();
  std::vector<ModelId> picked;
  std::size_t real = 0;
  data->for_each([&](const SnapshotRef& r) {
    if (r.name().rfind("synthetic_", 0) != 0 && picked.size() < queries / 2) {
      picked.push_back(r.id());
      ++real;
    }
  });
  if (ids.empty()) {
    std::cerr << "the index holds no model (" << data->corrupt.size() << " left out as corrupt)\n";
    return 1;
  }
  std::mt19937_64 rng(7);
  while (picked.size() < queries) picked.push_back(ids[rng() % ids.size()]);
  SearchOptions fast;
  fast.rank.k = 10;
  fast.rank.threads = 1;
  SearchOptions exact = fast;
  exact.exact = true;
  std::vector<double> fast_ms, exact_ms, nn_score_real, nn_score_synthetic;
  double overlap = 0.0, overlap_real = 0.0;
  for (std::size_t q = 0; q < picked.size(); ++q) {
    auto t = Clock::now();
    auto f = index->search_similar(picked[q], fast);
    fast_ms.push_back(ms_since(t));
    t = Clock::now();
    auto e = index->search_similar(picked[q], exact);
    exact_ms.push_back(ms_since(t));
    if (!f || !e) {
      std::cerr << "search " << picked[q] << ": " << (f ? e.error().message : f.error().message) << "\n";
      return 1;
    }
    std::set<ModelId> want;
    for (const auto& h : *e) want.insert(h.id);
    std::size_t hit = 0;
    for (const auto& h : *f) hit += want.count(h.id);
    overlap += static_cast<double>(hit);
    if (q < real) overlap_real += static_cast<double>(hit);
    if (!e->empty()) (q < real ? nn_score_real : nn_score_synthetic).push_back(e->front().score);
  }
  out["queries"] = picked.size();
  out["real_queries"] = real;
  out["recall_at_10"] = overlap / (10.0 * static_cast<double>(picked.size()));
  out["recall_at_10_real"] = real ? overlap_real / (10.0 * static_cast<double>(real)) : 0.0;
  out["prefiltered_ms"] = {{"p50", percentile(fast_ms, 0.5)}, {"p99", percentile(fast_ms, 0.99)}, {"max", percentile(fast_ms, 1.0)}};
  out["exhaustive_ms"] = {{"p50", percentile(exact_ms, 0.5)}, {"p99", percentile(exact_ms, 0.99)}};
  out["nn_score"] = {{"real_p50", percentile(nn_score_real, 0.5)}, {"real_p10", percentile(nn_score_real, 0.1)},
                     {"synthetic_p50", percentile(nn_score_synthetic, 0.5)}, {"synthetic_p10", percentile(nn_score_synthetic, 0.1)}};

  // 4. An ingest's index update: put() as a whole (SQLite commit, snapshot
  // segment copy, prefilter insert) and the prefilter insert alone, under
  // labels no model has.
  {
    static const std::vector<NewModel> b = base_models({});
    std::vector<double> put_ms, add_ms;
    Prefilter* prefilter = index->prefilter();
    for (int i = 0; i < 40; ++i) {
      const NewModel m = topomatch::testing::synthetic_scale_model(b.front(), 900000000 + static_cast<std::uint64_t>(i), 0);
      auto t = Clock::now();
      auto put = index->put(m);
      put_ms.push_back(ms_since(t));
      if (!put) return 1;
      const auto signature = spectral_signature(*m.spectral, m.topo);
      const ModelId unused = ModelId{1} << 40 | i;
      t = Clock::now();
      prefilter->add(unused, signature);
      add_ms.push_back(ms_since(t));
      prefilter->remove(unused);
      (void)index->remove(put->record.id);
    }
    out["ingest_put_ms_p50"] = percentile(put_ms, 0.5);
    out["prefilter_add_ms_p50"] = percentile(add_ms, 0.5);
  }
  std::cout << out.dump(2) << std::endl;
  return 0;
}
