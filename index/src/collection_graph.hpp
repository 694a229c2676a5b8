// The diffusion graph of the stored collection (core/match diffusion.hpp),
// kept by the Index beside the snapshot: a node per model with a spectral
// signature, its neighbour lists found by the same ranking a search uses
// (every model below the prefilter's min_models, the prefilter's candidates
// from there on, so that an ingest stays cheap at a million models).
//
// Loaded or built when the Index opens (in the background for a large
// collection), reconciled after a reload; each put adds the model and
// gives new lists to the models its own lists name (the models it is most
// likely to enter the lists of); each remove gives new lists to the models
// that named it. So a model's lists are exact after any change near it and
// may lag behind a change far from it by one neighbour, which the next
// change near it or the next start repairs.
//
// Thread-safe: searches walk the graph under a shared lock, changes (called
// under the Index's write mutex) take it exclusively.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/index/prefilter.hpp"
#include "topomatch/index/snapshot.hpp"
#include "topomatch/match/diffusion.hpp"
#include "topomatch/match/rank.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <shared_mutex>
#include <span>
#include <unordered_map>
#include <vector>

namespace topomatch::index {

class CollectionGraph {
public:
  explicit CollectionGraph(DiffusionOptions options = {}) : graph_(options) {}

  /// Every model of `data` a node; `prefilter` (or nullptr) as in search.
  void build(const SnapshotData& data, const Prefilter* prefilter);
  /// Models just entered into `data` (ids with a spectral signature; others
  /// are ignored), and the models their lists name.
  void add(const SnapshotData& data, std::span<const ModelId> ids, const Prefilter* prefilter);
  /// A model just erased from `data`, and the models that named it.
  void remove(const SnapshotData& data, ModelId id, const Prefilter* prefilter);

  /// The ranking of `query` by the collection over `pool` (every model, or
  /// the prefilter's candidates), as rank_spectral_diffused; `self` is a
  /// stored query's own id (0: an upload). Hits are of `data`.
  std::vector<SnapshotHit> search(const SnapshotData& data, const SpectralCollection& pool,
                                  std::span<const ModelId> pool_ids, const SpectralSignature& query,
                                  const RankOptions& options, ModelId self) const;

  std::size_t size() const;
  std::size_t memory_bytes() const;

  /// What a load or reconcile did.
  struct Report {
    bool loaded = false;        ///< the file was read and used
    std::string why_not;        ///< where it was not: missing, damaged, other options
    std::size_t added = 0;      ///< models the file lacked (or a build's snapshot did)
    std::size_t removed = 0;    ///< nodes of models no longer stored
    std::size_t refreshed = 0;  ///< models whose signature changed (reindex), re-listed
  };
  /// Reads `file` (save's) and reconciles it with `data`. Where the file is
  /// missing, damaged or of other options the graph is left empty and
  /// Report::loaded is false: the caller builds.
  Report load(const std::filesystem::path& file, const SnapshotData& data, const Prefilter* prefilter);
  /// Makes the graph hold exactly `data`'s models with their current
  /// signatures: gone models leave, new ones enter, changed ones are
  /// re-listed (each with the models near it, as add and remove do).
  Report reconcile(const SnapshotData& data, const Prefilter* prefilter);
  /// Writes the graph to `file` (a temporary file renamed over it).
  /// Errors: io_error.
  Expected<void> save(const std::filesystem::path& file) const;

  /// Models to rank or to look for lists in: every model with a spectral
  /// signature, or the prefilter's candidates for one.
  struct Pool {
    SpectralCollection signatures;
    std::vector<ModelId> ids;
  };
  static Pool everything(const SnapshotData& data);

private:
  static Pool candidates_for(const SnapshotData& data, const SpectralSignature& s, const Prefilter& prefilter);
  bool exact(const SnapshotData& data, const Prefilter* prefilter) const;
  /// The lists of model `id` (signature `s`) in `pool`, as slots, ranked on
  /// `threads` (RankOptions::threads); the caller holds the lock.
  Neighbourhood lists_of(const SpectralSignature& s, ModelId id, const Pool& pool, unsigned threads) const;
  std::uint32_t slot_for(ModelId id);
  void refresh(const SnapshotData& data, std::span<const std::uint32_t> slots, const Prefilter* prefilter,
               const Pool* all);

  /// add, remove and reconcile's work; the caller holds the lock.
  void add_locked(const SnapshotData& data, std::span<const ModelId> ids, const Prefilter* prefilter);
  void remove_locked(const SnapshotData& data, ModelId id, const Prefilter* prefilter);
  /// No node at all.
  void clear_locked();

  mutable std::shared_mutex mutex_;
  DiffusionGraph graph_;
  std::unordered_map<ModelId, std::uint32_t> slot_of_;
  std::vector<ModelId> id_of_;  ///< by slot; 0 = free
  std::vector<std::uint64_t> print_of_;  ///< by slot: signature_print of the signature listed with
  std::vector<std::uint32_t> free_;
};

}  // namespace topomatch::index
