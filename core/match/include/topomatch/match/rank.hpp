// Ranking a query against a collection, by any method: top-k, deterministic
// ties, both cores for large collections.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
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

/// The same with the ShapeDNA baseline (shapedna_similarity; no terms).
std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options = {});

}  // namespace topomatch
