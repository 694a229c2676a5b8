// Ranking a query against a collection, by any method: top-k, deterministic
// ties, both cores for large collections.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/match/diffusion.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace topomatch {

struct RankOptions {
  MatchOptions match;                ///< the paper method's W_t, W_s
  std::size_t k = 10;    ///< results returned; 0 = all
  unsigned threads = 0;  ///< 0 = hardware concurrency (used only for large collections)
  SpectralCalibration spectral;      ///< the spectral method's constants
  /// Spectral method: how the shape term joins the ranking (shape_gate).
  ShapeFusion shape;
  /// Spectral method: rank by the distance averaged with the query's nearest
  /// entry's (query expansion, rank_spectral).
  bool expand = true;
  /// Spectral method: the distance ranked by. Empty: the product's D
  /// (spectral_distance with `spectral`), whose triangle inequality prunes the
  /// expanded ranking and whose hits carry per-term scores. Another distance
  /// (eval's term ablations) ranks every entry by it and its hits carry no
  /// terms; `direct` is then exp(-d / tau) of that distance.
  std::function<double(const SpectralSignature&, const SpectralSignature&)> spectral_metric;
};

struct RankedHit {
  std::size_t index = 0;  ///< position in the collection
  double score = 0.0;
  /// The method's per-term scores, named by term_names(method) (method.hpp):
  /// paper {saddles, maxima}, spectral {spectrum, shapedna, hks, shape}; unused ones 0.
  TermScores terms{};
  /// The spectral method's score of the query alone, before expansion
  /// (equal to `score` without it); the other methods' `score`.
  double direct = 0.0;
  /// The spectral method: the score's per-term scores are those of the two
  /// models' affine copies, which were nearer than their canonical ones
  /// (SpectralScores::affine): a stretched or sheared likeness.
  bool affine = false;
  /// A diffused ranking (merged_ranking): the positions of the one to three
  /// entries that carried most of the score (DiffusedScore::via).
  std::vector<std::size_t> via{};
  /// A diffused ranking: whether the walk reached the entry (the others
  /// follow in the direct order, at score 0).
  bool diffused = false;
};

/// Spectral fused distances at or below this are the query's own descriptor
/// up to rounding (a rotated copy comes out at 0, a mesh written out and read
/// back at about 1e-6; a model's 75% decimation at about 0.02, two poses of
/// one class at about 0.3): query expansion never takes such an entry as the
/// neighbour, and ranks it at D' = d / 2, ahead of every other entry.
inline constexpr double spectral_copy_distance = 1e-4;

/// The entries a spectral ranking runs over, by position: one span, a
/// snapshot's segments one after another, or a prefilter's candidates. Holds
/// pointers only: the signatures must outlive it.
class SpectralCollection {
public:
  SpectralCollection() = default;
  explicit SpectralCollection(std::span<const SpectralSignature> entries) { append(entries); }
  void reserve(std::size_t n) { entries_.reserve(n); }
  void append(std::span<const SpectralSignature> entries) {
    for (const SpectralSignature& e : entries) entries_.push_back(&e);
  }
  void push_back(const SpectralSignature& entry) { entries_.push_back(&entry); }
  std::size_t size() const noexcept { return entries_.size(); }
  const SpectralSignature& operator[](std::size_t i) const noexcept { return *entries_[i]; }

private:
  std::vector<const SpectralSignature*> entries_;
};

/// The entry of a collection nearest to a spectral query beyond
/// spectral_copy_distance, ties by ascending position: what a ranking is
/// expanded with (none where every entry is a copy of the query).
struct SpectralNeighbour {
  std::size_t index = 0;
  double distance = 0.0;  ///< D(query, entry), by options.spectral_metric when set
};
std::optional<SpectralNeighbour> spectral_neighbour(const SpectralSignature& query, const SpectralCollection& collection,
                                                    const RankOptions& options = {});

/// The k most similar entries of `collection`, best first; equal scores are
/// ordered by ascending index. Returns no Error: the only failure is running
/// out of memory (or threads), and then the std::bad_alloc / std::system_error
/// of whichever worker thread failed first is rethrown on the calling thread
/// once all have been joined, never std::terminate. Callers that must not
/// throw catch it; the server's request path does, in
/// api::Service::handle_request.
std::vector<RankedHit> rank(const Signature& query, std::span<const Signature> collection,
                            const RankOptions& options = {});

/// The same with the D2 baseline (d2_similarity; no terms).
std::vector<RankedHit> rank_d2(const D2Descriptor& query, std::span<const D2Descriptor> collection,
                               const RankOptions& options = {});

/// The same with the spectral method's global score (spectral_scores; the
/// points are matched only for the hits shown, spectral_points_match): the
/// one spectral ranking, which the CLI, eval and the index (over all its
/// segments, or over the prefilter's candidates) all call.
/// D(q, x) is the spectral distance through the query's shape gate
/// (ShapeFusion, options.shape): the gate is set from the query's distances
/// to this collection, so the same query may rank a model differently in
/// another collection. The gate is shut where either lacks the shape term and
/// under options.spectral_metric.
/// With options.expand the query is expanded by its nearest entry n (the
/// nearest beyond spectral_copy_distance, ties by ascending position): entry
/// x is ranked by exp(-(D(q, x) + D(n, x)) / 2 / tau), which pulls up what
/// resembles the query's best match as well as the query (docs/method.md,
/// "Query expansion"), and an entry within spectral_copy_distance (a stored
/// copy of the query) is ranked at D' = d / 2: copies come first, an exact
/// one at score 1; `terms` and `direct` stay those of the query alone (D(n, x)
/// is taken through the query's gate).
std::vector<RankedHit> rank_spectral(const SpectralSignature& query, const SpectralCollection& collection,
                                     const RankOptions& options = {});
std::vector<RankedHit> rank_spectral(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                     const RankOptions& options = {});

/// The query's place in a diffusion graph over `collection` (positions as
/// nodes, diffusion.hpp): its `k` nearest entries by the distance the
/// spectral method ranks by (through the query's shape gate), its `k`
/// nearest by the shape term alone (d_shape / c_shape; none where the query
/// lacks it), and its gate's openness. The entry at `exclude` (a stored
/// query's own position, and in eval's upload protocol the query taken out)
/// are left out of both lists and of the gate's statistics; so are entries
/// without the shape term from the shape list.
Neighbourhood spectral_neighbourhood(const SpectralSignature& query, const SpectralCollection& collection,
                                     std::size_t k, const RankOptions& options = {},
                                     std::span<const std::size_t> exclude = {});

/// A diffused ranking and the direct one of the same query merged (nodes of
/// `diffused` are positions of the collection `direct` ranks): the entries
/// the walk reached first, by diffused score, scaled so that the best has
/// the best direct score; then the others in the direct order, at score 0.
/// Hits keep the direct ranking's terms, direct score and affine flag where
/// it has the entry (a top-k one may not: those are left at 0 for the caller
/// to describe). The direct ranking's first hit stays first: diffusion
/// re-orders what follows the query's nearest model (it kept NN where the
/// walk alone lost it, on faust_r5k and psb_train). k = 0: all.
std::vector<RankedHit> merged_ranking(std::span<const DiffusedScore> diffused, std::span<const RankedHit> direct,
                                      std::size_t k = 0);

/// The graph a diffused ranking walks, and how the collection ranked maps
/// onto it: each position's slot, and each slot's signature (nullptr for a
/// slot whose model is gone).
struct SpectralGraphView {
  const DiffusionGraph* graph = nullptr;
  std::function<std::uint32_t(std::size_t position)> slot_of;
  std::function<const SpectralSignature*(std::uint32_t slot)> entry_of;
};

/// rank_spectral ranked by the collection (diffusion.hpp): the query's
/// neighbourhood in `collection` seeds a walk on the graph; the nodes it
/// reaches rank by their diffused score, the rest after them in the direct
/// order, and the direct ranking's first stays first (merged_ranking).
/// Hits are indexed by slot, carry `via` slots, and every hit's terms and
/// direct score are those of the query alone. `exclude` (positions) and
/// `exclude_slot` are a stored query's own entry: it is neither a seed nor a
/// result. The walk may reach models outside `collection` (the prefilter's
/// candidates are a subset); view.entry_of describes them.
std::vector<RankedHit> rank_spectral_diffused(const SpectralSignature& query, const SpectralCollection& collection,
                                              const SpectralGraphView& view, const RankOptions& options = {},
                                              std::span<const std::size_t> exclude = {},
                                              std::uint32_t exclude_slot = UINT32_MAX);

/// The same with the ShapeDNA baseline (shapedna_similarity; no terms).
std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options = {});

}  // namespace topomatch
