// The in-memory ranking index: the ranking form of every stored model for
// every method (the paper's Signature, the D2 histogram, the spectral
// signature, the ShapeDNA eigenvalues), loaded from a Store at start and kept
// current by the Index (index.hpp), which puts and removes models.
//
// Consistency: the contents are an immutable SnapshotData behind a
// std::shared_ptr<const SnapshotData>. Readers take the current pointer (a
// short lock just to copy it) and rank against it for as long as they like; a
// change builds a new SnapshotData (copy-on-write of the segments it touches,
// the others shared) and swaps the pointer. So a
// reader sees each model whole or not at all, never a half-applied change, and
// never blocks a writer for longer than a pointer copy. Changes are serialized
// by a second mutex. All member functions are thread-safe.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/index/store_types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace topomatch::index {


/// One model as the snapshot holds it.
struct SnapshotEntry {
  ModelId id = 0;
  std::string name;
  std::optional<std::string> label;
  Signature signature;
  std::optional<D2Descriptor> d2;
  std::optional<SpectralSignature> spectral;
  std::optional<ShapeDnaDescriptor> shapedna;
};

/// The entry of a stored row, or nullopt when a blob fails validation.
std::optional<SnapshotEntry> snapshot_entry_of(const IndexRow& row);
/// Builds the entry for a model just stored.
SnapshotEntry snapshot_entry(ModelId id, const NewModel& model);

/// The models of one segment that have a method's ranking form: the values,
/// contiguous for rank(), and the row (index into the segment's ids) of each.
template <class T>
struct SnapshotColumn {
  std::vector<T> values;
  std::vector<std::uint32_t> rows;
  /// The value of `row`, or nullptr.
  const T* of_row(std::size_t row) const noexcept;
};

/// Up to snapshot_segment_models models of consecutive ids, structure of
/// arrays so that rank() gets contiguous spans. Row i of ids/names/labels/
/// signatures is one model, ascending id. Immutable once published.
struct SnapshotSegment {
  std::vector<ModelId> ids;
  std::vector<std::string> names;
  std::vector<std::optional<std::string>> labels;
  std::vector<Signature> signatures;  ///< the paper method: every model has one
  SnapshotColumn<D2Descriptor> d2;
  SnapshotColumn<SpectralSignature> spectral;
  SnapshotColumn<ShapeDnaDescriptor> shapedna;

  std::size_t size() const noexcept { return ids.size(); }
  /// Row of `id`, or nullopt (binary search on ids).
  std::optional<std::size_t> row(ModelId id) const noexcept;
  std::size_t memory_bytes() const noexcept;
};

/// A change copies the one segment it touches, never the whole collection:
/// at a million models an ingest copies about 1,000 models' signatures (a few
/// MB), not all of them (docs/scaling.md).
inline constexpr std::size_t snapshot_segment_models = 1024;

/// One model of a SnapshotData.
struct SnapshotRef {
  const SnapshotSegment* segment = nullptr;
  std::size_t row = 0;

  ModelId id() const noexcept { return segment->ids[row]; }
  const std::string& name() const noexcept { return segment->names[row]; }
  const std::optional<std::string>& label() const noexcept { return segment->labels[row]; }
  const Signature& signature() const noexcept { return segment->signatures[row]; }
  const D2Descriptor* d2() const noexcept { return segment->d2.of_row(row); }
  const SpectralSignature* spectral() const noexcept { return segment->spectral.of_row(row); }
  const ShapeDnaDescriptor* shapedna() const noexcept { return segment->shapedna.of_row(row); }
};

/// Immutable contents: segments in ascending id order, their id ranges
/// disjoint. Segments are shared between successive SnapshotData.
struct SnapshotData {
  std::vector<std::shared_ptr<const SnapshotSegment>> segments;
  std::vector<ModelId> corrupt;  ///< ids skipped at load: a blob failed validation
  std::size_t models = 0;
  std::size_t with_d2 = 0, with_spectral = 0, with_shapedna = 0;

  std::size_t size() const noexcept { return models; }
  /// The model of `id`, or nullopt (binary search on segments, then ids).
  std::optional<SnapshotRef> find(ModelId id) const noexcept;
  /// Every id, ascending (O(n): for tests and tools).
  std::vector<ModelId> ids() const;
  /// Models without the method's ranking form (stored by an older build).
  std::size_t missing(Method method) const noexcept;
  /// Bytes held (vectors' capacity, strings, signatures, histograms).
  std::size_t memory_bytes() const noexcept;
  /// f(SnapshotRef) for every model, ascending id.
  template <class F>
  void for_each(F&& f) const {
    for (const auto& s : segments)
      for (std::size_t r = 0; r < s->size(); ++r) f(SnapshotRef{s.get(), r});
  }
};

/// What a query brings, per method; the one searched must be set.
struct QueryDescriptors {
  std::optional<Signature> paper;
  std::optional<D2Descriptor> d2;
  std::optional<SpectralSignature> spectral;
  std::optional<ShapeDnaDescriptor> shapedna;
};

/// The query forms of every descriptor an analysis has.
QueryDescriptors query_descriptors(const Analysis& analysis);

struct SearchOptions {
  Method method = default_method;
  RankOptions rank;  ///< k (0 = all), W_t / W_s (paper), threads
  /// search_similar only: leave the query model itself out of the results.
  bool exclude_self = true;
  /// Index only (index.hpp): rank every stored model rather than re-rank the
  /// prefilter's candidates.
  bool exact = false;
  /// Index only: how many candidates the prefilter returns for the exact
  /// re-ranking; 0 = the index's setting.
  std::size_t candidates = 0;
  /// Index only, spectral method: rank by the collection (diffusion over the
  /// index's graph, collection_graph.hpp) where the index keeps one.
  bool diffuse = true;
  /// The stored model searched with (search_like_stored sets it), 0 for an
  /// upload: a stored query is neither a seed of its own walk nor a result.
  ModelId self = 0;
};

/// A stored model a diffused hit was reached through.
struct ViaModel {
  ModelId id = 0;
  std::string name;
};

struct SnapshotHit {
  ModelId id = 0;
  std::string name;
  std::optional<std::string> label;
  double score = 0.0;             ///< the method's similarity, in [0, 1]
  TermScores terms{};  ///< RankedHit::terms, named by term_names(method)
  double direct = 0.0;            ///< RankedHit::direct
  bool affine = false;            ///< RankedHit::affine
  /// Ranked by the collection (SearchOptions::diffuse): the stored models
  /// that carried most of the score (RankedHit::via), and whether the walk
  /// reached this model at all.
  std::vector<ViaModel> via{};
  bool diffused = false;
};

/// Best first, ties by ascending id: the order of every ranking.
bool better_hit(const SnapshotHit& a, const SnapshotHit& b) noexcept;

/// The query descriptors of stored model `id` for `method`. Errors:
/// not_found (no such model, or no descriptor of the method for it).
Expected<QueryDescriptors> query_of_stored(const SnapshotData& data, ModelId id, Method method);
/// Whether every stored model can be compared with a spectral query: each
/// has a spectral signature of the query's lengths. Errors: conflict, saying
/// to run reindex.
Expected<void> spectral_searchable(const SnapshotData& data, const SpectralSignature& query);
/// Removes `id` from hits and keeps at most k (0: all).
void drop_self(std::vector<SnapshotHit>& hits, ModelId id, std::size_t k);

/// A search by stored model: its descriptors as the query, `search(query,
/// options)` asked for one result more when the model itself is to be left
/// out, then the model dropped (Snapshot's and Index's search_similar).
template <class Search>
Expected<std::vector<SnapshotHit>> search_like_stored(const SnapshotData& data, ModelId id,
                                                      const SearchOptions& options, Search&& search) {
  auto query = query_of_stored(data, id, options.method);
  if (!query) return std::unexpected(query.error());
  SearchOptions inner = options;
  inner.self = id;
  if (options.exclude_self && inner.rank.k != 0) ++inner.rank.k;
  auto hits = search(*query, inner);
  if (!hits) return hits;
  if (options.exclude_self) drop_self(*hits, id, options.rank.k);
  return hits;
}

class Snapshot {
public:
  /// An empty snapshot.
  Snapshot();
  /// Reads every model of `store` (one consistent read transaction). Models
  /// with a blob that fails validation are left out and listed in
  /// data()->corrupt. Errors: database_error.
  static Expected<Snapshot> load(Store& store);

  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;
  Snapshot(Snapshot&&) noexcept;
  Snapshot& operator=(Snapshot&&) noexcept;
  ~Snapshot();

  /// The current contents; stays valid and unchanged however long it is held.
  std::shared_ptr<const SnapshotData> data() const;
  std::size_t size() const;

  /// Adds the models (or replaces those whose id is present), in one swap.
  void insert(std::vector<SnapshotEntry> entries);
  void insert(SnapshotEntry entry);
  /// Removes the model if present; true when it was.
  bool erase(ModelId id);

  /// The best matches of a query, best first (ties: ascending id), by
  /// options.method. Paper and D2: only stored models with the query's bands
  /// (or bins) are ranked, which matters only while a reindex to other
  /// options is half done. Spectral and ShapeDNA compare every model or
  /// none. Errors: bad_parameter (the query lacks the method's descriptor; no
  /// stored model has the query's bands), conflict (stored models lack the
  /// method's descriptor or have it of other options: run reindex).
  Expected<std::vector<SnapshotHit>> search(const QueryDescriptors& query, const SearchOptions& options = {}) const;
  /// The best matches of a stored model. Errors: not_found (no such id in the
  /// snapshot, or no descriptor of the method for it), those of search.
  Expected<std::vector<SnapshotHit>> search_similar(ModelId id, const SearchOptions& options = {}) const;

private:
  mutable std::mutex read_mutex_;   ///< guards data_ (held only to copy or swap the pointer)
  std::mutex write_mutex_;          ///< serializes insert/erase
  std::shared_ptr<const SnapshotData> data_;
};

}  // namespace topomatch::index
