#include "topomatch/index/prefilter.hpp"

#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/mesh/write_mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/index/index.hpp"

#include "sqlite_inspect.hpp"
#include "synthetic_collection.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <set>
#include <thread>

using namespace topomatch;
using namespace topomatch::storage;
using topomatch::testing::TempDir;

namespace {

/// Real descriptors of generated creatures (six species), extracted once.
const std::vector<NewModel>& creature_bases() {
  static const std::vector<NewModel> made = [] {
    std::vector<NewModel> out;
    for (int species = 0; species < 6; ++species) {
      ShapeOptions o;
      o.limbs = 4 + species % 3;
      o.species = species;
      o.target_vertices = 1500;
      auto shape = generate_shape(o);
      REQUIRE(shape);
      const std::string bytes = mesh_bytes(shape->mesh, MeshFormat::off);
      auto analysis = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), MeshFormat::off);
      REQUIRE(analysis);
      out.push_back(new_model("species" + std::to_string(species) + ".off", bytes, *analysis,
                              "species" + std::to_string(species)));
    }
    return out;
  }();
  return made;
}

/// `classes` x `members` perturbed models written to a fresh database.
void write_scale_collection(const std::filesystem::path& db, std::size_t classes, std::size_t members) {
  auto store = Store::open(db);
  REQUIRE(store);
  std::vector<NewModel> batch;
  for (std::size_t c = 0; c < classes; ++c)
    for (std::size_t m = 0; m < members; ++m) batch.push_back(topomatch::testing::synthetic_scale_model(creature_bases()[c % 6], c, m));
  REQUIRE(store->put_all(batch));
}

IndexOptions prefilter_options(std::size_t min_models = 0) {
  IndexOptions o;
  o.prefilter = PrefilterOptions{};
  o.prefilter->min_models = min_models;
  o.prefilter->candidates = 100;
  return o;
}

/// `o` with the collection's diffusion graph.
IndexOptions with_diffusion(IndexOptions o = {}) {
  o.diffusion = DiffusionOptions{};
  return o;
}

/// write_scale_collection into `db`, opened with a prefilter of 100 candidates.
Index opened_scale_index(const std::filesystem::path& db, std::size_t classes, std::size_t members) {
  write_scale_collection(db, classes, members);
  auto index = Index::open(db, prefilter_options());
  REQUIRE(index);
  return std::move(*index);
}

std::vector<ModelId> hit_ids(const std::vector<SnapshotHit>& hits) {
  std::vector<ModelId> out;
  for (const auto& h : hits) out.push_back(h.id);
  return out;
}

SearchOptions top_k(std::size_t k, bool exact) {
  SearchOptions o;
  o.rank.k = k;
  o.exact = exact;
  return o;
}

}  // namespace

TEST_CASE("prefilter vector: its distance is three times the spectral method's D", "[storage][prefilter]") {
  const auto a = spectral_signature(*creature_bases()[0].spectral, creature_bases()[0].topo);
  const auto b = spectral_signature(*creature_bases()[3].spectral, creature_bases()[3].topo);
  const auto va = prefilter_vector(a), vb = prefilter_vector(b);
  REQUIRE(va);
  REQUIRE(vb);
  CHECK(va->size() == prefilter_dimensions);
  CHECK(prefilter_distance(va->data(), vb->data()) == Approx(3.0 * spectral_scores(a, b).distance).epsilon(1e-4));
  CHECK(prefilter_distance(va->data(), va->data()) == 0.0f);
  SpectralSignature short_one = a;
  short_one.log_spectrum.resize(40);
  CHECK_FALSE(prefilter_vector(short_one));
}

TEST_CASE("prefilter vector: D is the nearer copy's, without an affine copy on either side, the canonical one's",
          "[storage][prefilter]") {
  const auto a = spectral_signature(*creature_bases()[1].spectral, creature_bases()[1].topo);
  const auto b = spectral_signature(*creature_bases()[4].spectral, creature_bases()[4].topo);
  REQUIRE(a.has_affine());
  REQUIRE(b.has_affine());
  const auto va = prefilter_vector(a), vb = prefilter_vector(b);
  REQUIRE(va);
  REQUIRE(vb);
  const SpectralScores s = spectral_scores(a, b);
  CHECK(prefilter_distance(va->data(), vb->data()) == Approx(3.0 * s.distance).epsilon(1e-4));
  SpectralSignature plain = b;
  plain.affine_log_spectrum.clear();
  plain.affine_eigenvalues.clear();
  plain.affine_hks.clear();
  const auto vp = prefilter_vector(plain);
  REQUIRE(vp);
  CHECK(prefilter_distance(va->data(), vp->data()) == Approx(3.0 * s.canonical_distance).epsilon(1e-4));
  // Only a stretched copy's affine copy is near: its D is the affine one.
  SpectralSignature stretched = a;
  for (float& x : stretched.log_spectrum) x += 0.3f;
  for (float& x : stretched.eigenvalues) x *= 1.35f;
  const auto vs = prefilter_vector(stretched);
  REQUIRE(vs);
  CHECK(prefilter_distance(va->data(), vs->data()) == Approx(0.0).margin(1e-6));
}

TEST_CASE("prefilter candidates: a query with an affine copy also gets the canonical search's", "[storage][prefilter]") {
  TempDir dir;
  auto index = opened_scale_index(dir / "scale.db", 60, 20);  // 1200 models
  REQUIRE(index.prefilter());
  const auto data = index.snapshot();
  for (const ModelId id : {ModelId{3}, ModelId{400}, ModelId{1111}}) {
    const auto ref = data->find(id);
    REQUIRE(ref);
    const SpectralSignature q = *ref->spectral();
    REQUIRE(q.has_affine());
    SpectralSignature canonical = q;
    canonical.affine_log_spectrum.clear();
    canonical.affine_eigenvalues.clear();
    canonical.affine_hks.clear();
    const auto both = index.prefilter()->candidates(q, 50);
    const auto only = index.prefilter()->candidates(canonical, 50);
    REQUIRE(only.size() == 50);
    CHECK(both.size() >= 50);
    CHECK(both.size() <= 100);
    const std::set<ModelId> got(both.begin(), both.end());
    CHECK(got.size() == both.size());  // no id twice
    for (const ModelId x : only) CHECK(got.count(x) == 1);
  }
}

TEST_CASE("prefiltered search: recall@10 against the exhaustive ranking, and the same scores", "[storage][prefilter]") {
  TempDir dir;
  auto index = opened_scale_index(dir / "scale.db", 150, 20);  // 3000 models
  REQUIRE(index.prefilter());
  CHECK(index.prefilter_report().built);
  CHECK(index.prefilter()->size() == 3000);
  double overlap = 0.0;
  const int queries = 60;
  for (int q = 0; q < queries; ++q) {
    const ModelId id = 1 + q * 47;
    auto fast = index.search_similar(id, top_k(10, false));
    auto exact = index.search_similar(id, top_k(10, true));
    REQUIRE(fast);
    REQUIRE(exact);
    REQUIRE(fast->size() == 10);
    const auto f = hit_ids(*fast), e = hit_ids(*exact);
    const std::set<ModelId> want(e.begin(), e.end());
    for (const ModelId x : f) overlap += want.count(x);
    CHECK(std::find(f.begin(), f.end(), id) == f.end());  // itself left out
    // Re-ranked exactly: a model found by both has the same score.
    for (const auto& h : *fast)
      for (const auto& g : *exact)
        if (h.id == g.id) CHECK(h.score == g.score);
  }
  const double recall = overlap / (10.0 * queries);
  INFO("recall@10 " << recall);
  CHECK(recall >= 0.99);
  CHECK(index.prefiltered(top_k(10, false)));
  CHECK_FALSE(index.prefiltered(top_k(10, true)));
  CHECK_FALSE(index.prefiltered(top_k(0, false)));
}

TEST_CASE("prefiltered search: expanded with k up to the candidate count, and not expanded, as the exhaustive one",
          "[storage][prefilter]") {
  TempDir dir;
  auto index = opened_scale_index(dir / "scale.db", 150, 20);  // 3000 models, 100 candidates
  for (const bool expand : {true, false}) {
    for (const std::size_t k : {std::size_t{10}, std::size_t{100}}) {
      double overlap = 0.0;
      const int queries = 30;
      for (int q = 0; q < queries; ++q) {
        const ModelId id = 7 + q * 97;
        SearchOptions fast_options = top_k(k, false), exact_options = top_k(k, true);
        fast_options.rank.expand = exact_options.rank.expand = expand;
        auto fast = index.search_similar(id, fast_options);
        auto exact = index.search_similar(id, exact_options);
        REQUIRE(fast);
        REQUIRE(exact);
        REQUIRE(fast->size() == k);
        const auto e = hit_ids(*exact);
        const std::set<ModelId> want(e.begin(), e.end());
        for (const auto& h : *fast) {
          overlap += want.count(h.id);
          if (!expand) CHECK(h.score == h.direct);
          // The same neighbour on both paths gives the same expanded scores.
          for (const auto& g : *exact)
            if (h.id == g.id) CHECK(h.score == g.score);
        }
      }
      const double recall = overlap / (static_cast<double>(k) * queries);
      INFO("expand " << expand << " k " << k << " recall " << recall);
      CHECK(recall >= 0.99);
    }
  }
}

TEST_CASE("spectral search over several segments expands by the nearest model of all of them", "[storage][prefilter]") {
  TempDir dir;
  const auto db = dir / "segments.db";
  write_scale_collection(db, 60, 40);  // 2400 models: three snapshot segments
  auto index = Index::open(db);
  REQUIRE(index);
  const auto data = index->snapshot();
  REQUIRE(data->segments.size() >= 3);
  const std::vector<ModelId> ids = data->ids();
  std::vector<SpectralSignature> all;
  for (const ModelId id : ids) all.push_back(*data->find(id)->spectral());
  std::size_t reordered = 0;
  for (const ModelId id : {ModelId{5}, ModelId{1300}, ModelId{2399}}) {
    const SpectralSignature& query = *data->find(id)->spectral();
    for (const bool expand : {true, false}) {
      SearchOptions o = top_k(30, true);
      o.rank.expand = expand;
      auto hits = index->search_similar(id, o);
      REQUIRE(hits);
      RankOptions whole;
      whole.k = 31;
      whole.expand = expand;
      auto expected = rank_spectral(query, all, whole);
      std::erase_if(expected, [&](const RankedHit& h) { return ids[h.index] == id; });
      expected.resize(30);
      REQUIRE(hits->size() == 30);
      for (std::size_t i = 0; i < 30; ++i) {
        CHECK((*hits)[i].id == ids[expected[i].index]);
        CHECK((*hits)[i].score == expected[i].score);
        CHECK((*hits)[i].direct == expected[i].direct);
        if (!expand) CHECK((*hits)[i].score == (*hits)[i].direct);
      }
      if (expand) {
        auto plain = index->search_similar(id, [&] {
          SearchOptions p = top_k(30, true);
          p.rank.expand = false;
          return p;
        }());
        REQUIRE(plain);
        reordered += hit_ids(*plain) != hit_ids(*hits);
      }
    }
  }
  CHECK(reordered > 0);  // the expansion changes some ranking
}

TEST_CASE("prefilter: ingest then search finds it, delete then search never returns it", "[storage][prefilter]") {
  TempDir dir;
  auto index = opened_scale_index(dir / "live.db", 30, 10);
  // A member of a new class, and its twin: each other's nearest.
  const NewModel twin_a = topomatch::testing::synthetic_scale_model(creature_bases()[1], 999, 1);
  const NewModel twin_b = topomatch::testing::synthetic_scale_model(creature_bases()[1], 999, 2);
  auto a = index.put(twin_a);
  auto b = index.put(twin_b);
  REQUIRE(a);
  REQUIRE(b);
  auto hits = index.search_similar(a->record.id, top_k(5, false));
  REQUIRE(hits);
  REQUIRE_FALSE(hits->empty());
  CHECK(hits->front().id == b->record.id);
  REQUIRE(index.remove(b->record.id));
  for (const ModelId q : {a->record.id, ModelId{1}, ModelId{150}}) {
    auto after = index.search_similar(q, top_k(50, false));
    REQUIRE(after);
    for (const auto& h : *after) CHECK(h.id != b->record.id);
  }
  CHECK(index.prefilter()->size() == 301);
}

TEST_CASE("prefilter file: reloaded, reconciled with the database, rebuilt when damaged", "[storage][prefilter]") {
  TempDir dir;
  const auto db = dir / "kept.db";
  write_scale_collection(db, 20, 10);
  const auto file = prefilter_file_for(db);
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    CHECK(index->prefilter_report().built);
    CHECK(index->prefilter_report().why_built == "missing");
  }
  REQUIRE(std::filesystem::exists(file));
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    INFO(index->prefilter_report().why_built);
    CHECK(index->prefilter_report().loaded);
    CHECK(index->prefilter_report().added == 0);
    CHECK(index->prefilter_report().removed == 0);
    CHECK(index->prefilter_report().replaced == 0);
  }
  // Changes made without the prefilter (a command-line ingest and remove) are
  // picked up at the next open, as after a crash that lost the last save.
  {
    auto store = Store::open(db);
    REQUIRE(store);
    REQUIRE(store->put(topomatch::testing::synthetic_scale_model(creature_bases()[2], 500, 0)));
    REQUIRE(store->remove(7));
  }
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    const auto& r = index->prefilter_report();
    INFO(r.why_built);
    CHECK(r.loaded);
    CHECK(r.added == 1);
    CHECK(r.removed == 1);
    CHECK(index->prefilter()->size() == 200);
    auto hits = index->search_similar(8, top_k(200, false));
    REQUIRE(hits);
    for (const auto& h : *hits) CHECK(h.id != 7);
    // The reconciled graph was saved at open: a kill now (the file copied
    // aside stands for what a killed process leaves) costs the next start no
    // reconciliation.
    std::filesystem::copy_file(file, dir / "at-open.prefilter", std::filesystem::copy_options::overwrite_existing);
  }
  std::filesystem::copy_file(dir / "at-open.prefilter", file, std::filesystem::copy_options::overwrite_existing);
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    const auto& r = index->prefilter_report();
    CHECK(r.loaded);
    CHECK(r.added == 0);
    CHECK(r.removed == 0);
  }
  // A damaged graph file is detected by its header and rebuilt, not trusted.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(file) / 2));
    const char junk[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    f.write(junk, sizeof junk);
  }
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    CHECK(index->prefilter_report().built);
    CHECK(index->prefilter_report().why_built.find("checksum") != std::string::npos);
  }
  // So is a truncated one, and a header of another format.
  std::filesystem::resize_file(file, 100);
  {
    auto index = Index::open(db, prefilter_options());
    REQUIRE(index);
    CHECK(index->prefilter_report().built);
  }
  topomatch::testing::write_file(std::filesystem::path(file.string() + ".meta"), std::string(48, 'x'));
  auto index = Index::open(db, prefilter_options());
  REQUIRE(index);
  CHECK(index->prefilter_report().why_built == "its header is of another format");
}

TEST_CASE("prefilter: a follow that reloads (the change log no longer reaches back) reconciles the graph", "[storage][prefilter][follow]") {
  TempDir dir;
  const auto db = dir / "behind.db";
  write_scale_collection(db, 20, 10);
  auto serving = Index::open(db, prefilter_options());
  REQUIRE(serving);
  REQUIRE(serving->prefilter()->size() == 200);
  const SpectralSignature removed_copy = *serving->snapshot()->find(7)->spectral();
  const SpectralSignature* removed_signature = &removed_copy;
  ModelId added = 0;
  {
    auto other = Store::open(db);
    REQUIRE(other);
    REQUIRE(other->remove(7));
    added = other->put(topomatch::testing::synthetic_scale_model(creature_bases()[3], 900, 0)).value().id;
  }
  const auto last = topomatch::testing::query_int(db, "SELECT max(seq) FROM changes");
  topomatch::testing::exec_sql(db, "DELETE FROM changes WHERE seq < " + std::to_string(last));
  REQUIRE(serving->follow());
  CHECK(serving->reloads() == 1);
  CHECK(serving->prefilter()->size() == 200);
  // The graph itself holds the new model and not the removed one (rerank
  // would hide a stale candidate; the graph must not have one).
  const SpectralSignature* added_signature = serving->snapshot()->find(added)->spectral();
  REQUIRE(added_signature);
  CHECK(serving->prefilter()->candidates(*added_signature, 1) == std::vector<ModelId>{added});
  const auto every = serving->prefilter()->candidates(*removed_signature, 300);
  CHECK(every.size() == 200);
  CHECK(std::find(every.begin(), every.end(), ModelId{7}) == every.end());
  auto hits = serving->search_similar(added, top_k(10, false));
  REQUIRE(hits);
  auto all = serving->search_similar(8, top_k(200, false));
  REQUIRE(all);
  for (const auto& h : *all) CHECK(h.id != 7);
  auto again = serving->search_similar(added, top_k(10, true));
  REQUIRE(again);
  CHECK(hit_ids(*hits) == hit_ids(*again));  // the prefiltered answer is the exhaustive one here
}

TEST_CASE("prefilter file: its checksum keeps its value, and a damaged link list is caught before use", "[storage][prefilter]") {
  TempDir dir;
  // The value earlier builds wrote for these bytes (words mixed, the tail byte by byte).
  topomatch::testing::write_file(dir / "bytes", "topomatch!123");
  CHECK(prefilter_file_checksum(dir / "bytes") == std::uint64_t{0xd4d94ca1b28c40e9ULL});
  CHECK_FALSE(prefilter_file_checksum(dir / "missing"));

  const auto db = dir / "graph.db";
  write_scale_collection(db, 10, 10);
  REQUIRE(Index::open(db, prefilter_options()));
  const auto file = prefilter_file_for(db);
  // hnswlib's layout: 96 bytes of header, the nodes, then per node the byte
  // size of its upper-level links. The first size made impossible, the file
  // the same size: the graph is refused while it is read, and rebuilt.
  std::uint64_t count = 0, per_element = 0;
  {
    std::ifstream in(file, std::ios::binary);
    in.seekg(16);
    in.read(reinterpret_cast<char*>(&count), 8);
    in.read(reinterpret_cast<char*>(&per_element), 8);
  }
  REQUIRE(count == 100);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(96 + count * per_element));
    const std::uint32_t impossible = 0xfffffff0u;
    f.write(reinterpret_cast<const char*>(&impossible), 4);
  }
  auto index = Index::open(db, prefilter_options());
  REQUIRE(index);
  CHECK(index->prefilter_report().built);
  CHECK(index->prefilter_report().why_built == "a link list has an impossible size");
  CHECK(index->prefilter()->size() == 100);
}

TEST_CASE("prefilter: small collections are ranked exhaustively", "[storage][prefilter]") {
  TempDir dir;
  const auto db = dir / "small.db";
  write_scale_collection(db, 5, 4);
  auto index = Index::open(db, prefilter_options(4096));
  REQUIRE(index);
  CHECK_FALSE(index->prefiltered(top_k(10, false)));
  auto hits = index->search_similar(1, top_k(10, false));
  auto exact = index->search_similar(1, top_k(10, true));
  REQUIRE(hits);
  REQUIRE(exact);
  CHECK(hit_ids(*hits) == hit_ids(*exact));
}

TEST_CASE("prefilter recall on the shared sets' real models inside a synthetic 20,000", "[storage][prefilter][shared]") {
  const auto shared = topomatch::testing::shared_data_or_skip("prefilter recall on TOSCA and FAUST");
  if (!shared) return;
  // The real models (stored as they are), extracted two at a time.
  std::vector<std::filesystem::path> files;
  for (const char* set : {"tosca_r5k", "faust_r5k"})
    for (const auto& entry : std::filesystem::directory_iterator(*shared / set))
      if (entry.path().extension() == ".off") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() > 100);
  std::vector<std::optional<NewModel>> real(files.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < files.size();) {
      const std::string bytes = topomatch::testing::read_file(files[i]);
      auto a = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), MeshFormat::off);
      if (a) real[i] = new_model(files[i].filename().string(), bytes, *a, files[i].parent_path().filename().string());
    }
  };
  std::thread helper(work);
  work();
  helper.join();
  TempDir dir;
  const auto db = dir / "mixed.db";
  std::vector<ModelId> real_ids;
  {
    auto store = Store::open(db);
    REQUIRE(store);
    std::vector<NewModel> batch;
    for (auto& m : real)
      if (m) batch.push_back(std::move(*m));
    const std::size_t n_real = batch.size();
    for (std::size_t i = 0; batch.size() < 20000; ++i)
      batch.push_back(topomatch::testing::synthetic_scale_model(batch[i % n_real], i / 12, i % 12));
    auto put = store->put_all(batch);
    REQUIRE(put);
    for (std::size_t i = 0; i < n_real; ++i) real_ids.push_back((*put)[i].id);
  }
  auto index = Index::open(db, prefilter_options(4096));
  REQUIRE(index);
  double overlap = 0.0;
  for (const ModelId id : real_ids) {
    auto fast = index->search_similar(id, top_k(10, false));
    auto exact = index->search_similar(id, top_k(10, true));
    REQUIRE(fast);
    REQUIRE(exact);
    const auto e = hit_ids(*exact);
    const std::set<ModelId> want(e.begin(), e.end());
    for (const auto& h : *fast) overlap += want.count(h.id);
  }
  const double recall = overlap / (10.0 * static_cast<double>(real_ids.size()));
  INFO("recall@10 over " << real_ids.size() << " real queries: " << recall);
  CHECK(recall >= 0.99);
}

TEST_CASE("diffused search: the graph follows put and remove, hits say via which models, never the query",
          "[storage][diffusion]") {
  TempDir dir;
  write_scale_collection(dir / "graph.db", 6, 5);
  for (const bool prefiltered : {false, true}) {
    const IndexOptions o = with_diffusion(prefiltered ? prefilter_options() : IndexOptions{});
    auto opened = Index::open(dir / "graph.db", o);
    REQUIRE(opened);
    Index& index = *opened;
    CHECK(index.graph_size() == 30);
    CHECK(index.graph_memory_bytes() > 0);
    SearchOptions options = top_k(10, false);
    CHECK(index.diffused(options));
    CHECK(index.prefiltered(options) == prefiltered);
    const auto data = index.snapshot();
    const auto ids = data->ids();
    auto hits = index.search_similar(ids.front(), options);
    REQUIRE(hits);
    REQUIRE(hits->size() == 10);
    const std::string label = *data->find(ids.front())->label();
    bool any_via = false;
    for (const SnapshotHit& h : *hits) {
      CHECK(h.id != ids.front());
      CHECK(h.direct > 0.0);
      for (const ViaModel& v : h.via) {
        CHECK(v.id != ids.front());
        CHECK(v.id != h.id);
        CHECK(data->find(v.id));
        any_via = true;
      }
    }
    CHECK(any_via);
    // The class's four other members lead.
    for (std::size_t r = 0; r < 4; ++r) CHECK((*hits)[r].label == label);

    // diffuse off: the direct ranking, as the snapshot ranks.
    options.diffuse = false;
    CHECK_FALSE(index.diffused(options));
    auto direct = index.search_similar(ids.front(), options);
    REQUIRE(direct);
    for (const SnapshotHit& h : *direct) {
      CHECK(h.via.empty());
      CHECK_FALSE(h.diffused);
    }
    options.diffuse = true;

    // A new class of two: each other's first, and in the graph.
    auto a = index.put(topomatch::testing::synthetic_scale_model(creature_bases()[1], 999, 1));
    auto b = index.put(topomatch::testing::synthetic_scale_model(creature_bases()[1], 999, 2));
    REQUIRE(a);
    REQUIRE(b);
    CHECK(index.graph_size() == 32);
    auto twin = index.search_similar(a->record.id, options);
    REQUIRE(twin);
    REQUIRE_FALSE(twin->empty());
    CHECK(twin->front().id == b->record.id);
    // Removed: neither a result nor a via of anyone's.
    REQUIRE(index.remove(b->record.id));
    CHECK(index.graph_size() == 31);
    for (const ModelId q : {a->record.id, ids.front(), ids.back()}) {
      auto after = index.search_similar(q, top_k(31, false));
      REQUIRE(after);
      for (const SnapshotHit& h : *after) {
        CHECK(h.id != b->record.id);
        for (const ViaModel& v : h.via) CHECK(v.id != b->record.id);
      }
    }
    REQUIRE(index.remove(a->record.id));
  }
}

TEST_CASE("diffusion graph file: saved, loaded and reconciled with the database, rebuilt when damaged",
          "[storage][diffusion]") {
  TempDir dir;
  const auto db = dir / "kept.db";
  write_scale_collection(db, 4, 4);
  IndexOptions o = with_diffusion();
  std::vector<SnapshotHit> before;
  ModelId query = 0;
  {
    auto index = Index::open(db, o);
    REQUIRE(index);
    CHECK(index->graph_report().find("built") != std::string::npos);
    query = index->snapshot()->ids().front();
    auto hits = index->search_similar(query, top_k(8, false));
    REQUIRE(hits);
    before = *hits;
  }
  REQUIRE(std::filesystem::exists(graph_file_for(db)));
  {
    auto index = Index::open(db, o);
    REQUIRE(index);
    CHECK(index->graph_report() == "diffusion graph loaded (0 added, 0 removed, 0 re-listed)");
    CHECK(index->graph_size() == 16);
    auto hits = index->search_similar(query, top_k(8, false));
    REQUIRE(hits);
    REQUIRE(hits->size() == before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      CHECK((*hits)[i].id == before[i].id);
      CHECK((*hits)[i].score == Approx(before[i].score).epsilon(1e-6));
    }
  }
  // Changed while no index had it open: one model gone, one new.
  ModelId gone = 0;
  {
    auto store = Store::open(db);
    REQUIRE(store);
    gone = before.front().id;
    REQUIRE(store->remove(gone));
    REQUIRE(store->put(topomatch::testing::synthetic_scale_model(creature_bases()[5], 77, 0)));
  }
  {
    auto index = Index::open(db, o);
    REQUIRE(index);
    CHECK(index->graph_report() == "diffusion graph loaded (1 added, 1 removed, 0 re-listed)");
    CHECK(index->graph_size() == 16);
    auto hits = index->search_similar(query, top_k(16, false));
    REQUIRE(hits);
    for (const SnapshotHit& h : *hits) {
      CHECK(h.id != gone);
      for (const ViaModel& v : h.via) CHECK(v.id != gone);
    }
  }
  // Damaged: built again.
  {
    std::fstream f(graph_file_for(db), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x5a');
  }
  {
    auto index = Index::open(db, o);
    REQUIRE(index);
    CHECK(index->graph_report().find("checksum") != std::string::npos);
    CHECK(index->graph_size() == 16);
  }
  {
    std::ofstream(graph_file_for(db), std::ios::binary | std::ios::trunc) << "TMDIFF";
    auto index = Index::open(db, o);
    REQUIRE(index);
    CHECK(index->graph_report().find("truncated") != std::string::npos);
    CHECK(index->graph_size() == 16);
  }
}

TEST_CASE("diffusion graph: a large collection's build runs in the background and catches up with changes",
          "[storage][diffusion]") {
  TempDir dir;
  const auto db = dir / "late.db";
  write_scale_collection(db, 6, 6);
  IndexOptions o = with_diffusion();
  o.graph_build_limit = 0;  // every collection is "large"
  auto opened = Index::open(db, o);
  REQUIRE(opened);
  std::optional<Index> index(std::move(*opened));
  CHECK(index->graph_report().find("in the background") != std::string::npos);
  // (A second open, below, finds the file the build saved, in the background too.)
  // Searches work meanwhile, ranked by the query alone until the graph is in.
  const ModelId query = index->snapshot()->ids().front();
  REQUIRE(index->search_similar(query, top_k(5, false)));
  auto put = index->put(topomatch::testing::synthetic_scale_model(creature_bases()[2], 88, 0));
  REQUIRE(put);
  for (int i = 0; i < 600 && index->graph_size() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(index->graph_size() == 37);
  CHECK(index->diffused(top_k(5, false)));
  auto hits = index->search_similar(put->record.id, top_k(5, false));
  REQUIRE(hits);
  CHECK(std::any_of(hits->begin(), hits->end(), [](const SnapshotHit& h) { return h.diffused; }));
  index.reset();
  REQUIRE(std::filesystem::exists(graph_file_for(db)));
  auto again = Index::open(db, o);
  REQUIRE(again);
  for (int i = 0; i < 600 && again->graph_size() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK(again->graph_size() == 37);
}
