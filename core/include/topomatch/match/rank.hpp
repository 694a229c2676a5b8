// Ranking a query against a collection, by any method: top-k, deterministic
// ties, both cores for large collections.
#pragma once

#include "topomatch/descriptor/d2_descriptor.hpp"
#include "topomatch/descriptor/spectral_descriptor.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace topomatch {

struct RankOptions {
  MatchOptions match;                ///< the paper method's W_t, W_s
  std::size_t k = 10;    ///< results returned; 0 = all
  unsigned threads = 0;  ///< 0 = hardware concurrency (used only for large collections)
  SpectralCalibration spectral;      ///< the spectral method's constants
};

struct RankedHit {
  std::size_t index = 0;  ///< position in the collection
  double score = 0.0;
  /// The method's per-term scores, named by term_names(method) (method.hpp):
  /// paper {saddles, maxima}, spectral {spectrum, shapedna, hks}; unused ones 0.
  std::array<double, 3> terms{};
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
std::vector<RankedHit> rank_spectral(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                     const RankOptions& options = {});

/// The same with the ShapeDNA baseline (shapedna_similarity; no terms).
std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options = {});

}  // namespace topomatch
