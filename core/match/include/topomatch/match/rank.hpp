// Ranking a query against a collection, by any method: top-k, deterministic
// ties, both cores for large collections.
#pragma once

#include "topomatch/model/d2_descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace topomatch {

struct RankOptions {
  MatchOptions match;                ///< the paper method's W_t, W_s
  std::size_t k = 10;    ///< results returned; 0 = all
  unsigned threads = 0;  ///< 0 = hardware concurrency (used only for large collections)
  SpectralCalibration spectral;      ///< the spectral method's constants
  /// Spectral method: rank by the distance averaged with the query's nearest
  /// entry's (query expansion, rank_spectral).
  bool expand = true;
};

struct RankedHit {
  std::size_t index = 0;  ///< position in the collection
  double score = 0.0;
  /// The method's per-term scores, named by term_names(method) (method.hpp):
  /// paper {saddles, maxima}, spectral {spectrum, shapedna, hks}; unused ones 0.
  std::array<double, 3> terms{};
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

/// D' of an entry at fused distance d from the query: (d + D(n, x)) / 2, or
/// d / 2 for a copy of the query (d <= spectral_copy_distance), whose
/// distance to the neighbour is then not computed (`to_neighbour()` gives it).
template <class ToNeighbour>
double expanded_distance(double d, ToNeighbour&& to_neighbour) {
  return d <= spectral_copy_distance ? 0.5 * d : 0.5 * (d + to_neighbour());
}

/// The entry of a collection nearest to a spectral query.
struct SpectralNeighbour {
  std::size_t index = 0;
  double distance = 0.0;  ///< SpectralScores::distance
};

/// What a spectral ranking is expanded with: the query's neighbour and its
/// distance to the query (none: the query's own order).
struct SpectralExpansion {
  const SpectralSignature* neighbour = nullptr;
  double distance = 0.0;
};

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
/// points are matched only for the hits shown, spectral_points_match).
/// With options.expand the query is expanded by its nearest entry n
/// (nearest_of: the nearest beyond spectral_copy_distance, ties by
/// ascending index): entry x is ranked by exp(-(D(q, x) + D(n, x)) / 2 / tau),
/// which pulls up what resembles the query's best match as well as the
/// query (docs/method.md, "Query expansion"), and an entry within
/// spectral_copy_distance (a stored copy of the query) is ranked at
/// D' = d / 2: copies come first, an exact one at score 1; `terms` and
/// `direct` stay those of the query alone.
std::vector<RankedHit> rank_spectral(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                     const RankOptions& options = {});

/// rank_spectral in its two passes, for collections held in several spans
/// (storage's segments): D(query, x) for every entry; the nearest of them
/// beyond spectral_copy_distance (nearest_of, over all spans' distances);
/// and the expanded ranking of each span with that neighbour and the span's
/// distances (precondition: one distance per entry, asserted).
std::vector<double> spectral_distances(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                       const RankOptions& options);
std::optional<SpectralNeighbour> nearest_of(std::span<const double> distances);
std::vector<RankedHit> rank_spectral_expanded(const SpectralSignature& query, const SpectralExpansion& expansion,
                                              std::span<const double> distances,
                                              std::span<const SpectralSignature> collection, const RankOptions& options);

/// The same with the ShapeDNA baseline (shapedna_similarity; no terms).
std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options = {});

}  // namespace topomatch
