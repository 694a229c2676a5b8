#include "topomatch/api/json_match.hpp"

#include <nlohmann/json.hpp>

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

TEST_CASE("match_options_json and ranked_hit_json name their fields", "[api][json_match]") {
  REQUIRE(api::match_options_json({0.3, 0.7}).at("ws") == 0.7);
  const auto paper = api::ranked_hit_json(RankedHit{4, 0.9, {0.8, 1.0, 0.0}}, Method::paper);
  REQUIRE(paper.at("maximum_score") == 1.0);
  REQUIRE(paper.at("terms").at("saddles") == 0.8);
  REQUIRE(paper.at("terms").size() == 2);
  const auto spectral = api::ranked_hit_json(RankedHit{4, 0.9, {0.7, 0.8, 0.95}}, Method::spectral);
  REQUIRE(spectral.at("terms").at("spectrum") == 0.7);
  REQUIRE(spectral.at("terms").at("hks") == 0.95);
  REQUIRE_FALSE(spectral.contains("saddle_score"));
  REQUIRE(spectral.at("affine") == false);
  REQUIRE_FALSE(paper.contains("affine"));
  REQUIRE(api::ranked_hit_json(RankedHit{4, 0.9, {0.7, 0.8, 0.95}, 0.9, true}, Method::spectral).at("affine") == true);
  REQUIRE(api::ranked_hit_json(RankedHit{4, 0.5, {}}, Method::d2).at("terms").empty());
}
