// The model index a serving process works with: the Store (SQLite, the only
// copy of anything), the in-memory ranking Snapshot, and the lock that keeps
// the two in step, in one object, so that no caller can change one without
// the other or in the wrong order.
//
// Writes (put, remove) run on the writer connection under the write lock:
// the SQLite transaction commits first, then the snapshot changes, so a
// search may briefly miss a model that is already stored but never returns
// one that is not. Reads (get, list, descriptor, ...) run on their own
// read-only connections: the database is in WAL mode, so they never wait
// behind a write transaction and see only committed models. Searches read
// the snapshot, and with a prefilter (prefilter.hpp) the spectral method's
// searches re-rank its candidates exactly rather than rank every model.
// Every member function is thread-safe.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/index/prefilter.hpp"
#include "topomatch/index/snapshot.hpp"
#include "topomatch/index/store_types.hpp"
#include "topomatch/match/diffusion.hpp"

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace topomatch::index {

struct IndexOptions {
  StoreOptions store;
  /// Read-only connections for reads, used in turn. An in-memory database
  /// (":memory:", private to one connection) reads on the writer instead.
  unsigned readers = 2;
  /// The spectral method's prefilter, kept in `prefilter_file` (default
  /// prefilter_file_for(path)); none: every search ranks every model, and
  /// nothing is built (what one-off commands that only write want).
  std::optional<PrefilterOptions> prefilter;
  std::filesystem::path prefilter_file;
  /// The collection's diffusion graph (collection_graph.hpp), built at open
  /// and kept current; none: searches rank by the query alone (what one-off
  /// commands that only write want).
  std::optional<DiffusionOptions> diffusion;
  /// Where the graph is kept between runs (default graph_file_for(path));
  /// an in-memory database keeps none.
  std::filesystem::path graph_file;
  /// A collection of more models than this reads (or, without a usable
  /// file, builds) its graph on a thread of its own (searches rank by the
  /// query alone until it is ready): an open at a million models does not
  /// wait for it.
  std::size_t graph_build_limit = 2048;
};

/// The diffusion graph's file beside a database: `<database>.graph`.
std::filesystem::path graph_file_for(const std::filesystem::path& database);

/// What put() made of a model: its row as now stored, and whether it was
/// there already (identical bytes: nothing was written).
struct Stored {
  ModelRecord record;
  bool existed = false;
};

class Index {
public:
  /// Opens the database (creating it when options.store allows), loads the
  /// snapshot in one read transaction and reads the collection's descriptor
  /// options. Errors: those of Store::open and Snapshot::load.
  static Expected<Index> open(const std::filesystem::path& path, const IndexOptions& options = {});

  Index(Index&&) noexcept;
  Index& operator=(Index&&) noexcept;
  ~Index();

  /// The options most stored descriptors were made with; nullopt for an
  /// empty collection. Queries must be described with them to be compared.
  const std::optional<CollectionOptions>& collection() const noexcept;
  /// What an operator should know about the collection as opened: models
  /// left out of the snapshot (corrupt blobs), descriptors of other options
  /// or of an older format (each says to run reindex). One line each.
  const std::vector<std::string>& warnings() const noexcept;

  // Ranking, on the snapshot.
  std::shared_ptr<const SnapshotData> snapshot() const;
  std::size_t size() const;
  /// Snapshot::search; for the spectral method with a prefilter, unless
  /// options.exact or k = 0 or the collection is smaller than the
  /// prefilter's min_models, the exact ranking of the prefilter's candidates.
  Expected<std::vector<SnapshotHit>> search(const QueryDescriptors& query, const SearchOptions& options = {}) const;
  /// Snapshot::search_similar, with the prefilter as search().
  Expected<std::vector<SnapshotHit>> search_similar(ModelId id, const SearchOptions& options = {}) const;

  // Reads, on a read connection: the Store functions of the same names.
  Expected<ModelRecord> get(ModelId id) const;
  Expected<std::optional<ModelId>> find_by_sha256(std::string_view sha256_hex) const;
  Expected<ModelPage> list(const ModelQuery& query = {}) const;
  Expected<std::uint64_t> count() const;
  Expected<std::vector<LabelCount>> labels() const;
  Expected<std::optional<std::string>> mesh_bytes(ModelId id) const;
  Expected<Descriptor> descriptor(ModelId id) const;
  Expected<SpectralDescriptor> spectral(ModelId id) const;

  // Writes: Store and snapshot together.
  /// Store::put, then the snapshot gains the model; the record is read back
  /// under the same lock, so a remove() racing the put cannot turn a done
  /// put into not_found. Errors: those of Store::put and Store::get.
  Expected<Stored> put(const NewModel& model);
  /// Store::remove, then the snapshot loses the model. Errors: not_found,
  /// database_error, database_busy.
  Expected<void> remove(ModelId id);

  const std::filesystem::path& path() const noexcept;

  /// Applies what other processes changed in the database since open or the
  /// last call (their ingests, deletes and reindexes, from the change log
  /// the schema's triggers write): the snapshot and the prefilter follow the
  /// file. Cheap when nothing changed (one PRAGMA data_version). `serve`
  /// calls it every --follow-ms. Returns the changes applied (a reload
  /// counts its models). The log keeps only its last entries (schema.hpp,
  /// v5): an index that fell further behind reloads the snapshot from the
  /// database and reconciles the prefilter with it. Errors: database_error,
  /// database_busy.
  Expected<std::size_t> follow();
  /// How many times follow() had to reload.
  std::size_t reloads() const noexcept;

  /// The prefilter, or nullptr; what opening it found.
  const Prefilter* prefilter() const noexcept;
  Prefilter* prefilter() noexcept;
  const PrefilterReport& prefilter_report() const noexcept;
  /// Wall seconds open() spent loading the snapshot (the prefilter's file
  /// loads beside it: prefilter_report().seconds).
  double snapshot_seconds() const noexcept;
  /// Prefilter::save (nothing to do without one). The destructor saves too,
  /// ignoring errors; a prefilter file that missed changes is reconciled at
  /// the next open.
  Expected<void> save_prefilter();
  /// Whether a search with these options would use the prefilter.
  bool prefiltered(const SearchOptions& options) const;
  /// Whether a search with these options ranks by the collection.
  bool diffused(const SearchOptions& options) const;
  /// Models in the diffusion graph (0 without one), and its bytes.
  std::size_t graph_size() const;
  std::size_t graph_memory_bytes() const;
  /// What opening did with the graph (loaded and reconciled, or built and
  /// why; "in the background" for a large collection without a file), for
  /// the start-up log.
  const std::string& graph_report() const noexcept;

private:
  /// follow() without its catch.
  Expected<std::size_t> follow_changes();
  /// The whole snapshot read again, the prefilter reconciled with it; the
  /// caller holds the write mutex. Returns the models loaded.
  Expected<std::size_t> reload();

  struct State;
  explicit Index(std::unique_ptr<State> state);
  Store& reader() const;
  std::unique_ptr<State> state_;
};

}  // namespace topomatch::index
