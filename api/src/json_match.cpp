#include "topomatch/api/json_match.hpp"

#include <nlohmann/json.hpp>

namespace topomatch::api {

nlohmann::json match_options_json(const MatchOptions& options) {
  return {{"wt", options.wt}, {"ws", options.ws}};
}

nlohmann::json point_pairs_json(const std::vector<PointMatch>& pairs) {
  nlohmann::json out = nlohmann::json::array();
  for (const PointMatch& p : pairs)
    out.push_back({{"a", p.a}, {"b", p.b}, {"kind", std::string(to_string(p.kind))}, {"similarity", p.similarity}});
  return out;
}

nlohmann::json model_match_json(const ModelMatch& match) {
  nlohmann::json j{{"score", match.score}, {"saddle_score", match.saddle_score}, {"maximum_score", match.maximum_score}};
  if (!match.pairs.empty()) j["pairs"] = point_pairs_json(match.pairs);
  return j;
}

nlohmann::json scores_json(Method method, double score, const TermScores& terms, double direct,
                           bool affine) {
  nlohmann::json j{{"score", score}};
  if (method == Method::spectral) {
    j["direct"] = direct;
    j["affine"] = affine;
  }
  auto& named = j["terms"] = nlohmann::json::object();
  const auto names = term_names(method);
  for (std::size_t i = 0; i < names.size(); ++i) named[std::string(names[i])] = terms[i];
  if (method == Method::paper) {
    j["saddle_score"] = terms[0];
    j["maximum_score"] = terms[1];
  }
  return j;
}

nlohmann::json ranked_hit_json(const RankedHit& hit, Method method) { return scores_json(method, hit.score, hit.terms, hit.direct, hit.affine);
}

}  // namespace topomatch::api
