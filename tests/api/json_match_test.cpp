#include "topomatch/api/json_match.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;

TEST_CASE("model_match_json names the scores and the pairs", "[api][json_match]") {
  ModelMatch m;
  m.score = 0.75;
  m.saddle_score = 0.5;
  m.maximum_score = 1.0;
  auto j = api::model_match_json(m);
  REQUIRE(j.at("score") == 0.75);
  REQUIRE(j.at("saddle_score") == 0.5);
  REQUIRE(j.at("maximum_score") == 1.0);
  REQUIRE_FALSE(j.contains("pairs"));
  m.pairs.push_back(PointMatch{3, 5, PointKind::saddle, 0.25});
  j = api::model_match_json(m);
  REQUIRE(j.at("pairs").size() == 1);
  REQUIRE(j["pairs"][0].at("a") == 3);
  REQUIRE(j["pairs"][0].at("b") == 5);
  REQUIRE(j["pairs"][0].at("kind") == "saddle");
  REQUIRE(j["pairs"][0].at("similarity") == 0.25);
}

TEST_CASE("retrieval_metrics_json holds every measure and 21 curve points", "[api][json_match]") {
  RetrievalMetrics m;
  m.nn = 1.0;
  m.p_at_r1 = 0.5;
  m.precision.fill(0.25);
  const auto j = api::retrieval_metrics_json(m);
  for (const char* key : {"nn", "ft", "st", "e", "dcg", "map", "p_at_r1"}) REQUIRE(j.contains(key));
  REQUIRE(j.at("nn") == 1.0);
  REQUIRE(j.at("pr").size() == pr_levels);
  REQUIRE(j["pr"][20].at("recall") == 1.0);
  REQUIRE(j["pr"][20].at("precision") == 0.25);
  REQUIRE(api::match_options_json({0.3, 0.7}).at("ws") == 0.7);
  REQUIRE(api::ranked_hit_json(RankedHit{4, 0.9, 0.8, 1.0}).at("maximum_score") == 1.0);
}
