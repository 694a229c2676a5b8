// JSON views of matching results: the same field names in the CLI's --json
// output, the HTTP API and the evaluation's metrics.json.
#pragma once

#include "topomatch/model/method.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/match/model_similarity.hpp"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <vector>

namespace topomatch::api {

/// {"wt": .., "ws": ..}
nlohmann::json match_options_json(const MatchOptions& options);

/// {"score", "saddle_score", "maximum_score"} and, when the match holds them,
/// "pairs": [{"a", "b", "kind": "maximum"|"saddle", "similarity"}] with a and b
/// indices into the two descriptors' points.
nlohmann::json model_match_json(const ModelMatch& match);

/// {"score", "terms": {name: score, ...}} with the method's term names
/// (term_names); the paper method also gives its terms as "saddle_score" and
/// "maximum_score", the names clients knew before; the spectral method adds
/// "direct", its score before query expansion (RankedHit::direct), and
/// "affine", whether the terms are those of the models' affine copies
/// (RankedHit::affine). The caller adds what identifies the hit (file name,
/// model id), which ranking does not know.
nlohmann::json scores_json(Method method, double score, const TermScores& terms, double direct,
                           bool affine);

/// scores_json of a hit.
nlohmann::json ranked_hit_json(const RankedHit& hit, Method method);

/// The spectral method's point pairs: [{"a", "b", "kind", "similarity"}].
nlohmann::json point_pairs_json(const std::vector<PointMatch>& pairs);

}  // namespace topomatch::api
