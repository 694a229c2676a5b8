#include "topomatch/match/diffusion.hpp"
#include "topomatch/match/rank.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>

using namespace topomatch;

namespace {

Neighbourhood lists(std::vector<GraphEdge> spectral, std::vector<GraphEdge> shape = {}, double openness = 0.0) {
  return Neighbourhood{std::move(spectral), std::move(shape), openness};
}

double row_sum(const DiffusionGraph& g, std::uint32_t slot) {
  double total = 0.0;
  for (const Transition& t : g.row(slot)) total += t.p;
  return total;
}

bool names(const DiffusionGraph& g, std::uint32_t from, std::uint32_t to) {
  const auto row = g.row(from);
  return std::any_of(row.begin(), row.end(), [&](const Transition& t) { return t.node == to; });
}

/// Two classes: A is a chain a0 - a1 - a2 - a3 - a4 (slots 0..4) whose ends are
/// far apart, B a tight cluster (slots 5..8) at a middling distance from a0.
DiffusionGraph chain_and_cluster(DiffusionOptions o = {}) {
  o.neighbours = 3;
  o.scale_rank = 2;
  DiffusionGraph g(o);
  g.set(0, lists({{1, 1.0f}, {5, 2.0f}, {2, 2.0f}}));
  g.set(1, lists({{0, 1.0f}, {2, 1.0f}, {3, 2.0f}}));
  g.set(2, lists({{1, 1.0f}, {3, 1.0f}, {0, 2.0f}}));
  g.set(3, lists({{2, 1.0f}, {4, 1.0f}, {1, 2.0f}}));
  g.set(4, lists({{3, 1.0f}, {2, 2.0f}, {5, 4.0f}}));
  for (std::uint32_t b = 5; b < 9; ++b) {
    std::vector<GraphEdge> near;
    for (std::uint32_t c = 5; c < 9; ++c)
      if (c != b) near.push_back({c, 0.5f});
    g.set(b, lists(near));
  }
  return g;
}

}  // namespace

TEST_CASE("diffusion graph: rows are normalised with a self loop and follow every change", "[diffusion]") {
  DiffusionGraph g;
  // Slot 0 names slot 2 before slot 2 exists: the edge counts once 2 is set.
  g.set(0, lists({{1, 1.0f}, {2, 2.0f}}));
  CHECK(names(g, 0, 1) == false);  // 1 is not a node yet
  g.set(1, lists({{0, 1.0f}}));
  g.set(2, lists({{0, 2.0f}, {1, 1.0f}}));
  for (std::uint32_t s = 0; s < 3; ++s) {
    CHECK(row_sum(g, s) == Approx(1.0));
    CHECK(names(g, s, s));  // the self loop
  }
  CHECK(names(g, 0, 1));
  CHECK(names(g, 0, 2));
  const auto& into_zero = g.pointing_to(0);
  CHECK(std::vector<std::uint32_t>(into_zero.begin(), into_zero.end()) == std::vector<std::uint32_t>{1, 2});

  g.clear(1);
  CHECK_FALSE(g.used(1));
  CHECK(g.row(1).empty());
  CHECK_FALSE(names(g, 0, 1));
  CHECK_FALSE(names(g, 2, 1));
  CHECK(row_sum(g, 0) == Approx(1.0));
  CHECK(row_sum(g, 2) == Approx(1.0));
  // Lists are cut to the graph's k.
  DiffusionOptions o;
  o.neighbours = 2;
  DiffusionGraph small(o);
  small.set(0, lists({{1, 1.0f}, {2, 1.5f}, {3, 2.0f}}));
  CHECK(small.neighbourhood(0).spectral.size() == 2);
}

TEST_CASE("diffusion graph: the shape list counts only with the node's gate openness", "[diffusion]") {
  DiffusionGraph g;
  g.set(1, lists({{0, 1.0f}}));
  g.set(2, lists({{0, 1.0f}}));
  g.set(0, lists({{1, 1.0f}}, {{2, 1.0f}}, 0.0));
  CHECK_FALSE(names(g, 0, 2));
  g.set(0, lists({{1, 1.0f}}, {{2, 1.0f}}, 1.0));
  CHECK(names(g, 0, 2));
  CHECK(row_sum(g, 0) == Approx(1.0));
}

TEST_CASE("diffuse: the collection reaches a chain's far end that the query alone ranks below another class",
          "[diffusion]") {
  const DiffusionGraph g = chain_and_cluster();
  // An upload near a0, nearer to the cluster than to a2 and a3.
  const Neighbourhood query = lists({{0, 0.5f}, {5, 1.5f}, {6, 1.6f}});
  const auto scores = diffuse(g, query, 0);
  REQUIRE(!scores.empty());
  for (std::size_t i = 1; i < scores.size(); ++i) CHECK(scores[i - 1].score >= scores[i].score);
  const auto position = [&](std::uint32_t node) {
    const auto it = std::find_if(scores.begin(), scores.end(), [&](const DiffusedScore& s) { return s.node == node; });
    return it == scores.end() ? scores.size() : static_cast<std::size_t>(it - scores.begin());
  };
  CHECK(position(0) == 0);
  // a1 and a2, which the query never saw, come before the cluster's 7 and 8.
  CHECK(position(1) < position(7));
  CHECK(position(2) < position(7));
  // a2 was reached through a1 (its out-neighbour carrying most of its score).
  const DiffusedScore& a2 = scores[position(2)];
  REQUIRE_FALSE(a2.via.empty());
  CHECK(a2.via.front() == 1);
  CHECK(std::find(a2.via.begin(), a2.via.end(), 2) == a2.via.end());

  // A stored query's own slot carries the walk but is never a result.
  const auto without = diffuse(g, lists({{1, 1.0f}, {2, 1.0f}}), 0, 0);
  CHECK(std::none_of(without.begin(), without.end(), [](const DiffusedScore& s) { return s.node == 0; }));
  // k cuts the list.
  CHECK(diffuse(g, query, 3).size() == 3);
}

TEST_CASE("diffuse: reach bounds every propagated vector", "[diffusion]") {
  DiffusionOptions o;
  o.reach = 2;
  const DiffusionGraph g = chain_and_cluster(o);
  const auto scores = diffuse(g, lists({{0, 0.5f}, {5, 1.5f}, {6, 1.6f}}), 0);
  // The last step's input keeps 2 entries: only they and their in-neighbours score.
  CHECK(scores.size() < 9);
  CHECK_FALSE(scores.empty());
  // Seeds that are no nodes start nothing.
  CHECK(diffuse(g, lists({{40, 0.1f}}), 0).empty());
}

TEST_CASE("merged_ranking: the walk's order first, the direct first hit kept first, the rest in direct order",
          "[diffusion]") {
  std::vector<RankedHit> direct(4);
  for (std::size_t i = 0; i < direct.size(); ++i) {
    direct[i].index = 10 + i;
    direct[i].score = 0.9 - 0.1 * static_cast<double>(i);
    direct[i].direct = direct[i].score;
  }
  const std::vector<DiffusedScore> walked{{12, 0.4, {11}}, {10, 0.3, {}}, {11, 0.2, {10, 12}}};
  const auto hits = merged_ranking(walked, direct);
  REQUIRE(hits.size() == 4);
  CHECK(hits[0].index == 10);  // the direct first stays first
  CHECK(hits[1].index == 12);
  CHECK(hits[2].index == 11);
  CHECK(hits[3].index == 13);  // not reached: after, at score 0
  CHECK(hits[3].score == 0.0);
  CHECK_FALSE(hits[3].diffused);
  CHECK(hits[1].diffused);
  CHECK(hits[1].via == std::vector<std::size_t>{11});
  // Scaled so that the best diffused score is the best direct score.
  CHECK(hits[1].score == Approx(0.9));
  CHECK(hits[0].score >= hits[1].score);
  // Terms and direct scores stay the query's own.
  CHECK(hits[1].direct == Approx(0.7));
  CHECK(merged_ranking(walked, direct, 2).size() == 2);
  // Nothing reached: the direct ranking.
  const auto alone = merged_ranking({}, direct);
  REQUIRE(alone.size() == 4);
  CHECK(alone[0].index == 10);
  CHECK(alone[1].index == 11);
}
