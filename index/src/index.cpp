#include "topomatch/index/index.hpp"

#include "collection_graph.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <future>
#include <thread>

namespace topomatch::index {

struct Index::State {
  Store writer;
  std::vector<Store> readers;   ///< empty for an in-memory database
  mutable std::atomic<std::size_t> next_reader{0};
  Snapshot snapshot;
  std::mutex write_mutex;       ///< held across a Store write and the snapshot change that follows it
  std::optional<CollectionOptions> collection;
  std::vector<std::string> warnings;
  std::optional<Prefilter> prefilter;
  PrefilterReport prefilter_report;
  /// The diffusion graph, once built or loaded (null before: searches then
  /// rank by the query alone); a background build swaps it in whole.
  std::shared_ptr<CollectionGraph> graph_ptr;
  mutable std::mutex graph_ptr_mutex;
  std::filesystem::path graph_file;
  std::thread graph_builder;
  std::size_t graph_unsaved = 0;
  std::string graph_report;

  std::shared_ptr<CollectionGraph> graph() const {
    const std::lock_guard lock(graph_ptr_mutex);
    return graph_ptr;
  }
  void set_graph(std::shared_ptr<CollectionGraph> g) {
    const std::lock_guard lock(graph_ptr_mutex);
    graph_ptr = std::move(g);
  }
  /// Saves the graph where it has a file.
  Expected<void> save_graph() {
    const auto g = graph();
    if (!g || graph_file.empty()) return {};
    if (auto saved = g->save(graph_file); !saved) return saved;
    graph_unsaved = 0;
    return {};
  }
  void save_graph_or_warn() {
    if (auto saved = save_graph(); !saved) warnings.push_back("cannot save the diffusion graph: " + saved.error().message);
  }
  void graph_changed(std::size_t n) {
    graph_unsaved += n;
    const auto g = graph();
    if (g && graph_unsaved >= std::max(prefilter_save_changes, g->size() / 16)) (void)save_graph();
  }
  double snapshot_seconds = 0.0;
  std::int64_t followed_seq = 0;     ///< change log entries up to this one are in the snapshot
  std::int64_t data_version = -1;    ///< the writer's PRAGMA data_version when last followed
  std::atomic<std::size_t> reloads{0};  ///< follow() fell behind the change log and read everything again

  ~State() {
    if (graph_builder.joinable()) graph_builder.join();
    if (prefilter) (void)prefilter->save();
    if (graph_unsaved > 0) (void)save_graph();
  }

  State(Store w, std::vector<Store> r, Snapshot s)
      : writer(std::move(w)), readers(std::move(r)), snapshot(std::move(s)) {}

  /// Loads the graph's file and reconciles it with the snapshot, or without a
  /// usable file builds it: here for a small collection, on a thread of its
  /// own for a larger one (searches rank by the query alone until it is
  /// swapped in, reconciled with what changed meanwhile, under the write
  /// mutex).
  void open_graph(const DiffusionOptions& options, std::filesystem::path file, std::size_t build_limit) {
    graph_file = std::move(file);
    const Prefilter* p = prefilter ? &*prefilter : nullptr;
    auto g = std::make_shared<CollectionGraph>(options);
    const auto data = snapshot.data();
    if (data->with_spectral > build_limit) {
      // A large collection's graph is read (or built) on a thread of its own:
      // the open does not wait for it (at a million models the file alone is
      // hundreds of MB).
      graph_report = "diffusion graph: loading in the background";
      graph_builder = std::thread([this, g = std::move(g), data, p] {
        try {
          const auto changes = [](const CollectionGraph::Report& r) { return r.added + r.removed + r.refreshed > 0; };
          bool changed = true;  // a build has not been saved
          if (const auto r = graph_file.empty() ? CollectionGraph::Report{} : g->load(graph_file, *data, p); r.loaded)
            changed = changes(r);
          else
            g->build(*data, p);
          const std::lock_guard lock(write_mutex);
          // Snapshots are replaced, never changed: the same one means nothing
          // was stored or removed meanwhile.
          if (const auto now = snapshot.data(); now != data) changed = changes(g->reconcile(*now, p)) || changed;
          set_graph(g);
          if (changed) (void)save_graph();
        } catch (const std::exception&) {
          // Out of memory: searches go on ranking by the query alone.
        }
      });
      return;
    }
    if (!graph_file.empty()) {
      const auto r = g->load(graph_file, *data, p);
      if (r.loaded) {
        graph_report = "diffusion graph loaded (" + std::to_string(r.added) + " added, " +
                       std::to_string(r.removed) + " removed, " + std::to_string(r.refreshed) + " re-listed)";
        set_graph(std::move(g));
        if (r.added + r.removed + r.refreshed > 0) save_graph_or_warn();
        return;
      }
      graph_report = "diffusion graph built: " + r.why_not;
    }
    g->build(*data, p);
    set_graph(std::move(g));
    save_graph_or_warn();
  }

  /// Where a whole snapshot is read: a reader when there is one, so that a
  /// long scan never holds the writer's connection.
  Store& scan_store() { return readers.empty() ? writer : readers.front(); }

  /// Stored models enter the prefilter before the snapshot, and leave it
  /// first: a search in between finds a candidate the snapshot does not have
  /// yet (or any more) and skips it, never the reverse.
  /// The diffusion graph follows the snapshot.
  void enter(std::vector<SnapshotEntry> entries) {
    if (entries.empty()) return;
    std::vector<ModelId> ids;
    for (const auto& e : entries) {
      ids.push_back(e.id);
      if (prefilter && e.spectral) {
        prefilter->add(e.id, *e.spectral);
        ++unsaved;
      }
    }
    snapshot.insert(std::move(entries));
    if (const auto g = graph()) {
      g->add(*snapshot.data(), ids, prefilter ? &*prefilter : nullptr);
      graph_changed(ids.size());
    }
    save_when_due();
  }
  void leave(ModelId id) {
    if (prefilter) {
      prefilter->remove(id);
      ++unsaved;
    }
    snapshot.erase(id);
    if (const auto g = graph()) {
      g->remove(*snapshot.data(), id, prefilter ? &*prefilter : nullptr);
      graph_changed(1);
    }
    save_when_due();
  }

  /// Changes to the graph since it was last saved. A process killed before
  /// its shutdown save leaves them to the next start's reconciliation; saved
  /// every prefilter_save_changes or a sixteenth of the graph, whichever is
  /// more, that work stays bounded (it grew with every kill before).
  std::size_t unsaved = 0;
  static constexpr std::size_t prefilter_save_changes = 1024;
  void save_when_due() {
    if (!prefilter || unsaved < std::max(prefilter_save_changes, prefilter->size() / 16)) return;
    if (prefilter->save()) unsaved = 0;
  }
};

Index::Index(std::unique_ptr<State> state) : state_(std::move(state)) {}
Index::Index(Index&&) noexcept = default;
Index& Index::operator=(Index&&) noexcept = default;
Index::~Index() = default;

namespace {

/// The prefilter's candidates (ascending ids) still in the snapshot, as a
/// collection to rank and the model of each of its positions.
struct Candidates {
  SpectralCollection signatures;
  std::vector<SnapshotRef> refs;
};

Candidates candidates_in(const SnapshotData& data, std::span<const ModelId> ids) {
  assert(std::is_sorted(ids.begin(), ids.end()));
  Candidates out;
  out.signatures.reserve(ids.size());
  out.refs.reserve(ids.size());
  for (const ModelId id : ids) {
    const auto ref = data.find(id);
    if (!ref || !ref->spectral()) continue;  // removed since the prefilter saw it
    out.signatures.push_back(*ref->spectral());
    out.refs.push_back(*ref);
  }
  return out;
}

/// The exact ranking of the candidates by the spectral method, best first,
/// as the whole snapshot is ranked (rank_spectral, expanded by the nearest
/// candidate).
std::vector<SnapshotHit> rerank(const Candidates& candidates, const SpectralSignature& query,
                                const SearchOptions& options) {
  std::vector<SnapshotHit> hits;
  for (const RankedHit& h : rank_spectral(query, candidates.signatures, options.rank)) {
    const SnapshotRef& ref = candidates.refs[h.index];
    hits.push_back(SnapshotHit{ref.id(), ref.name(), ref.label(), h.score, h.terms, h.direct, h.affine});
  }
  std::sort(hits.begin(), hits.end(), better_hit);
  return hits;
}

}  // namespace

Expected<Index> Index::open(const std::filesystem::path& path, const IndexOptions& options) {
  auto writer = Store::open(path, options.store);
  if (!writer) return std::unexpected(writer.error());
  std::vector<Store> readers;
  if (!writer->path().empty()) {
    StoreOptions read_options = options.store;
    read_options.read_only = true;
    read_options.create = false;
    for (unsigned i = 0; i < options.readers; ++i) {
      auto reader = Store::open(path, read_options);
      if (!reader) return std::unexpected(reader.error());
      readers.push_back(std::move(*reader));
    }
  }
  // The change log position first: a change committed while the snapshot
  // loads is then applied again by follow(), which is harmless.
  auto followed = writer->last_change();
  if (!followed) return std::unexpected(followed.error());
  auto data_version = writer->data_version();
  if (!data_version) return std::unexpected(data_version.error());
  // The prefilter's file is read and checked on a thread of its own while
  // the snapshot loads (both take seconds at a million models).
  const bool with_prefilter = options.prefilter && options.prefilter->enabled;
  const auto prefilter_file =
      options.prefilter_file.empty() ? prefilter_file_for(writer->path()) : options.prefilter_file;
  std::future<Prefilter> preloading;
  if (with_prefilter)
    preloading = std::async(std::launch::async, [&] { return Prefilter::preload(prefilter_file, *options.prefilter); });
  // On a reader when there is one (State::scan_store).
  const auto loading = std::chrono::steady_clock::now();
  auto snapshot = Snapshot::load(readers.empty() ? *writer : readers.front());
  const double snapshot_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loading).count();
  std::optional<Prefilter> preloaded;
  if (preloading.valid()) preloaded = preloading.get();
  if (!snapshot) return std::unexpected(snapshot.error());
  auto collection = writer->collection_options();
  if (!collection) return std::unexpected(collection.error());

  auto state = std::make_unique<State>(std::move(*writer), std::move(readers), std::move(*snapshot));
  state->collection = *collection;
  state->followed_seq = *followed;
  state->snapshot_seconds = snapshot_seconds;
  state->data_version = *data_version;
  if (preloaded) {
    if (auto ok = preloaded->reconcile(*state->snapshot.data(), &state->prefilter_report); !ok)
      return std::unexpected(ok.error());
    state->prefilter = std::move(*preloaded);
    // A new graph is saved at once (building it again costs minutes at a
    // million models), and so is one that reconciliation changed: otherwise
    // every start after a kill would redo the work of all the kills before.
    const PrefilterReport& r = state->prefilter_report;
    if (r.built || r.added + r.removed + r.replaced > 0)
      if (auto saved = state->prefilter->save(); !saved)
        state->warnings.push_back(saved.error().message + " (the prefilter works, but is rebuilt at the next start)");
  }
  if (options.diffusion) state->open_graph(*options.diffusion, options.graph_file.empty()
                                                                   ? graph_file_for(state->writer.path())
                                                                   : options.graph_file,
                                            options.graph_build_limit);
  for (const ModelId id : state->snapshot.data()->corrupt)
    state->warnings.push_back("model " + std::to_string(id) + " is left out of the index: its stored descriptor is corrupt");
  if (state->collection && state->collection->others > 0)
    state->warnings.push_back(std::to_string(state->collection->others) +
                              " models have descriptors of other options than the " +
                              std::to_string(state->collection->models) +
                              " that queries are described like (run reindex)");
  if (state->collection && state->collection->outdated > 0)
    state->warnings.push_back(std::to_string(state->collection->outdated) +
                              " models have descriptors of another format than this build's version " +
                              std::to_string(Descriptor::current_format_version) + " (run reindex)");
  if (state->collection && state->collection->spectral_missing + state->collection->spectral_outdated +
                                   state->collection->spectral_others > 0)
    state->warnings.push_back(std::to_string(state->collection->spectral_missing + state->collection->spectral_outdated +
                                             state->collection->spectral_others) +
                              " models have no spectral descriptor of this build's format and options, so the spectral "
                              "method (the default) refuses to search until `topomatch reindex` has run");
  if (state->collection && state->collection->shapedna_missing > 0)
    state->warnings.push_back(std::to_string(state->collection->shapedna_missing) +
                              " models have no ShapeDNA descriptor (run reindex to search with method shapedna)");
  return Index(std::move(state));
}

const std::optional<CollectionOptions>& Index::collection() const noexcept { return state_->collection; }
const std::vector<std::string>& Index::warnings() const noexcept { return state_->warnings; }
const std::filesystem::path& Index::path() const noexcept { return state_->writer.path(); }

std::shared_ptr<const SnapshotData> Index::snapshot() const { return state_->snapshot.data(); }
std::size_t Index::size() const { return state_->snapshot.size(); }

const Prefilter* Index::prefilter() const noexcept { return state_->prefilter ? &*state_->prefilter : nullptr; }
Prefilter* Index::prefilter() noexcept { return state_->prefilter ? &*state_->prefilter : nullptr; }
const PrefilterReport& Index::prefilter_report() const noexcept { return state_->prefilter_report; }
double Index::snapshot_seconds() const noexcept { return state_->snapshot_seconds; }

Expected<void> Index::save_prefilter() {
  if (!state_->prefilter) return {};
  return state_->prefilter->save();
}

bool Index::prefiltered(const SearchOptions& options) const {
  return state_->prefilter && options.method == Method::spectral && !options.exact && options.rank.k != 0 &&
         state_->snapshot.size() >= state_->prefilter->options().min_models;
}

bool Index::diffused(const SearchOptions& options) const {
  return state_->graph() && options.diffuse && options.method == Method::spectral;
}

std::size_t Index::graph_size() const {
  const auto g = state_->graph();
  return g ? g->size() : 0;
}
std::size_t Index::graph_memory_bytes() const {
  const auto g = state_->graph();
  return g ? g->memory_bytes() : 0;
}
const std::string& Index::graph_report() const noexcept { return state_->graph_report; }

std::filesystem::path graph_file_for(const std::filesystem::path& database) {
  if (database.empty()) return {};
  auto p = database;
  p += ".graph";
  return p;
}

Expected<std::vector<SnapshotHit>> Index::search(const QueryDescriptors& query, const SearchOptions& options) const {
  // Fetched once: a background build may swap it in meanwhile.
  const auto graph = options.diffuse && options.method == Method::spectral && query.spectral ? state_->graph() : nullptr;
  if (!prefiltered(options) || !query.spectral) {
    if (!graph) return state_->snapshot.search(query, options);
    const auto data = state_->snapshot.data();
    if (auto ok = spectral_searchable(*data, *query.spectral); !ok) return std::unexpected(ok.error());
    const auto pool = CollectionGraph::everything(*data);
    return graph->search(*data, pool.signatures, pool.ids, *query.spectral, options.rank, options.self);
  }
  const auto data = state_->snapshot.data();
  if (data->missing(Method::spectral) > 0) return state_->snapshot.search(query, options);  // says to reindex
  // At least twice k: re-ranking k from k candidates leaves the graph's
  // approximation no room (with query expansion, recall@100 from 100
  // candidates is 0.95 on the generated collection of the tests, 1.00 from 200).
  const std::size_t n =
      std::max(options.candidates ? options.candidates : state_->prefilter->options().candidates, 2 * options.rank.k);
  auto candidates = state_->prefilter->candidates(*query.spectral, n);
  if (candidates.empty()) return state_->snapshot.search(query, options);  // signatures of other lengths
  std::sort(candidates.begin(), candidates.end());
  if (options.rank.expand) {
    // Expansion ranks up models near the query's neighbour that need not be
    // near the query: the neighbour's own candidates join the query's.
    const Candidates first = candidates_in(*data, candidates);
    if (const auto nearest = spectral_neighbour(*query.spectral, first.signatures, options.rank)) {
      auto more = state_->prefilter->candidates(first.signatures[nearest->index], n);
      std::erase_if(more, [&](ModelId id) { return std::binary_search(candidates.begin(), candidates.end(), id); });
      const std::size_t had = candidates.size();
      candidates.insert(candidates.end(), more.begin(), more.end());
      std::sort(candidates.begin() + static_cast<std::ptrdiff_t>(had), candidates.end());
      std::inplace_merge(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(had), candidates.end());
    }
  }
  const Candidates pool = candidates_in(*data, candidates);
  if (graph) {
    std::vector<ModelId> ids;
    ids.reserve(pool.refs.size());
    for (const SnapshotRef& ref : pool.refs) ids.push_back(ref.id());
    return graph->search(*data, pool.signatures, ids, *query.spectral, options.rank, options.self);
  }
  return rerank(pool, *query.spectral, options);
}

Expected<std::vector<SnapshotHit>> Index::search_similar(ModelId id, const SearchOptions& options) const {
  if (!prefiltered(options) && !diffused(options)) return state_->snapshot.search_similar(id, options);
  return search_like_stored(*state_->snapshot.data(), id, options,
                            [this](const QueryDescriptors& q, const SearchOptions& o) { return search(q, o); });
}

Store& Index::reader() const {
  if (state_->readers.empty()) return state_->writer;
  const std::size_t i = state_->next_reader.fetch_add(1, std::memory_order_relaxed) % state_->readers.size();
  return state_->readers[i];
}

Expected<ModelRecord> Index::get(ModelId id) const { return reader().get(id); }
Expected<std::optional<ModelId>> Index::find_by_sha256(std::string_view sha256_hex) const {
  return reader().find_by_sha256(sha256_hex);
}
Expected<ModelPage> Index::list(const ModelQuery& query) const { return reader().list(query); }
Expected<std::uint64_t> Index::count() const { return reader().count(); }
Expected<std::vector<LabelCount>> Index::labels() const { return reader().labels(); }
Expected<std::optional<std::string>> Index::mesh_bytes(ModelId id) const { return reader().mesh_bytes(id); }
Expected<Descriptor> Index::descriptor(ModelId id) const { return reader().descriptor(id); }
Expected<SpectralDescriptor> Index::spectral(ModelId id) const { return reader().spectral(id); }

Expected<Stored> Index::put(const NewModel& model) {
  const std::lock_guard lock(state_->write_mutex);
  auto put = state_->writer.put(model);
  if (!put) return std::unexpected(put.error());
  if (!put->existed) {
    std::vector<SnapshotEntry> entry;
    entry.push_back(snapshot_entry(put->id, model));
    state_->enter(std::move(entry));
  }
  auto record = state_->writer.get(put->id);
  if (!record) return std::unexpected(record.error());
  return Stored{std::move(*record), put->existed};
}

Expected<std::size_t> Index::follow() {
  // A reload holds a second snapshot beside the live one: out of memory
  // there is an error for the caller (serve logs it and tries again), not
  // the end of the process.
  try {
    return follow_changes();
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("following the database: ") + e.what());
  }
}

Expected<std::size_t> Index::follow_changes() {
  const std::lock_guard lock(state_->write_mutex);
  auto version = state_->writer.data_version();
  if (!version) return std::unexpected(version.error());
  if (*version == state_->data_version) return std::size_t{0};
  std::size_t applied = 0;
  for (;;) {
    auto changes = state_->writer.changes_since(state_->followed_seq, 10000);
    if (!changes) return std::unexpected(changes.error());
    if (changes->empty()) break;
    if (changes->front().seq != state_->followed_seq + 1) {
      // The entries in between were dropped by the log's bound (schema.hpp,
      // v5): this index fell further behind than the log reaches. Read
      // everything again; the changes after it are applied as usual (a
      // change the reload already holds is applied twice, which is harmless).
      auto reloaded = reload();
      if (!reloaded) return std::unexpected(reloaded.error());
      applied += *reloaded;
      continue;
    }
    std::vector<SnapshotEntry> entries;
    const auto flush = [&] {
      state_->enter(std::move(entries));
      entries.clear();
    };
    for (const Change& c : *changes) {
      std::optional<SnapshotEntry> entry;
      bool gone = c.removed;
      if (!gone) {
        auto read = state_->writer.index_row(c.id, [&](const IndexRow& row) { entry = snapshot_entry_of(row); });
        if (!read && read.error().code != ErrorCode::not_found) return std::unexpected(read.error());
        gone = !read || !entry;  // deleted since, or corrupt: not ranked
      }
      if (gone) {
        flush();  // keep the order of a put and a later remove of one id
        state_->leave(c.id);
      } else {
        entries.push_back(std::move(*entry));
      }
      state_->followed_seq = c.seq;
      ++applied;
    }
    flush();
  }
  state_->data_version = *version;
  return applied;
}

Expected<std::size_t> Index::reload() {
  auto seq = state_->writer.last_change();
  if (!seq) return std::unexpected(seq.error());
  auto snapshot = Snapshot::load(state_->scan_store());
  if (!snapshot) return std::unexpected(snapshot.error());
  const std::size_t models = snapshot->size();
  state_->snapshot = std::move(*snapshot);
  if (state_->prefilter)
    if (auto ok = state_->prefilter->reconcile(*state_->snapshot.data()); !ok) return std::unexpected(ok.error());
  if (const auto g = state_->graph()) {
    const auto r = g->reconcile(*state_->snapshot.data(), state_->prefilter ? &*state_->prefilter : nullptr);
    state_->graph_changed(r.added + r.removed + r.refreshed);
  }
  state_->followed_seq = *seq;
  ++state_->reloads;
  return models;
}

std::size_t Index::reloads() const noexcept { return state_->reloads; }

Expected<void> Index::remove(ModelId id) {
  const std::lock_guard lock(state_->write_mutex);
  if (auto removed = state_->writer.remove(id); !removed) return std::unexpected(removed.error());
  state_->leave(id);
  return {};
}

}  // namespace topomatch::index
