// Model similarity (paper section 4): Sim_tp per point pair, maximum-weight
// maximum-cardinality bipartite matching per point type, Sim_model.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/match/signature.hpp"

#include <cstdint>
#include <vector>

namespace topomatch {

/// W_t and W_s of section 4; both 0.5 by default as in the paper's experiments.
struct MatchOptions {
  double wt = 0.5;  ///< weight of |G_norm(t1) - G_norm(t2)| against the curvature distance, in [0, 1]
  double ws = 0.5;  ///< weight of the saddle point-set similarity against the maxima's, in [0, 1]
};

/// One matched pair: indices into the two Descriptors' `points`.
struct PointMatch {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  PointKind kind = PointKind::maximum;
  double similarity = 0.0;
};

struct ModelMatch {
  double score = 0.0;          ///< Sim_model in [0, 1]
  double saddle_score = 0.0;   ///< Sim_pointset of the saddles
  double maximum_score = 0.0;  ///< Sim_pointset of the local maximum points
  std::vector<PointMatch> pairs;  ///< filled only when asked for
};

/// Sim_model(a, b); symmetric; Sim(a, a) = 1. Both signatures must have the same
/// `bands` (asserted). `with_pairs` fills ModelMatch::pairs.
ModelMatch model_similarity(const Signature& a, const Signature& b, const MatchOptions& options = {},
                            bool with_pairs = false);

}  // namespace topomatch
