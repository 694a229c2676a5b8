// Core-internal: Sim_model with early exit, for ranking's top-k.
#pragma once

#include "topomatch/match/model_similarity.hpp"

#include <optional>

namespace topomatch {

/// model_similarity(a, b, options) when that score can reach `floor`;
/// nullopt only when it is certainly below `floor` (decided by upper bounds
/// from the point counts and from each Sim_tp matrix's best entries, before
/// the assignment is solved). Exact: never drops a score >= floor.
std::optional<ModelMatch> model_similarity_at_least(const Signature& a, const Signature& b,
                                                    const MatchOptions& options, double floor);

}  // namespace topomatch
