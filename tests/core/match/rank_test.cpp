#include "topomatch/match/rank.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace topomatch;

namespace {

Signature random_signature(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Descriptor d;
  d.options.bands = 8;
  const std::size_t n = 1 + rng() % 10;
  for (std::size_t i = 0; i < n; ++i) {
    TopoPoint p;
    p.kind = (rng() % 3 == 0) ? PointKind::saddle : PointKind::maximum;
    p.g_norm = unit(rng);
    p.curvature.resize(8);
    for (auto& c : p.curvature) c = unit(rng);
    d.points.push_back(p);
  }
  return signature(d);
}

RankOptions options(std::size_t k, unsigned threads, const MatchOptions& match = {}) {
  RankOptions o;
  o.match = match;
  o.k = k;
  o.threads = threads;
  return o;
}

void require_ordered(const std::vector<RankedHit>& hits) {
  for (std::size_t i = 1; i < hits.size(); ++i) {
    const bool ok = hits[i - 1].score > hits[i].score ||
                    (hits[i - 1].score == hits[i].score && hits[i - 1].index < hits[i].index);
    REQUIRE(ok);
  }
}

}  // namespace

TEST_CASE("rank returns the k best, best first, with the partial scores", "[core][rank]") {
  std::mt19937_64 rng(11);
  std::vector<Signature> collection;
  for (int i = 0; i < 200; ++i) collection.push_back(random_signature(rng));
  const Signature query = collection[17];
  RankOptions o;
  o.k = 10;
  const auto hits = rank(query, collection, o);
  REQUIRE(hits.size() == 10);
  REQUIRE(hits[0].index == 17);
  REQUIRE(hits[0].score == Approx(1.0));
  require_ordered(hits);
  for (const auto& h : hits) {
    const ModelMatch m = model_similarity(query, collection[h.index], o.match);
    REQUIRE(h.score == m.score);
    REQUIRE(h.terms[0] == m.saddle_score);
    REQUIRE(h.terms[1] == m.maximum_score);
  }
  // No entry outside the top 10 beats the 10th.
  const auto all = rank(query, collection, options(0, 1, o.match));
  REQUIRE(all.size() == collection.size());
  require_ordered(all);
  for (std::size_t i = 0; i < 10; ++i) REQUIRE(all[i].index == hits[i].index);
}

TEST_CASE("rank breaks ties by ascending index", "[core][rank]") {
  std::mt19937_64 rng(12);
  const Signature s = random_signature(rng);
  std::vector<Signature> collection(50, s);
  const auto hits = rank(s, collection, options(5, 1));
  REQUIRE(hits.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) REQUIRE(hits[i].index == i);
}

TEST_CASE("rank gives the same list on one thread and on several", "[core][rank]") {
  std::mt19937_64 rng(13);
  std::vector<Signature> collection;
  for (int i = 0; i < 5000; ++i) collection.push_back(random_signature(rng));
  // Duplicates make ties across the threads' chunks.
  for (int i = 0; i < 300; ++i) collection.push_back(collection[static_cast<std::size_t>(i * 7)]);
  const Signature query = collection[3];
  const auto one = rank(query, collection, options(0, 1));
  const auto four = rank(query, collection, options(0, 4));
  REQUIRE(one.size() == four.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    REQUIRE(one[i].index == four[i].index);
    REQUIRE(one[i].score == four[i].score);
  }
  REQUIRE(rank(query, {}, RankOptions{}).empty());
  // The pruned top-k (bounds, one heap per thread) is the head of the full list.
  for (unsigned threads : {1u, 2u, 3u}) {
    const auto top = rank(query, collection, options(25, threads, {0.3, 0.6}));
    const auto full = rank(query, collection, options(0, 1, {0.3, 0.6}));
    REQUIRE(top.size() == 25);
    for (std::size_t i = 0; i < top.size(); ++i) {
      REQUIRE(top[i].index == full[i].index);
      REQUIRE(top[i].score == full[i].score);
    }
  }
}

TEST_CASE("rank_d2 orders by D2 similarity", "[core][rank]") {
  auto histogram = [](std::vector<float> h) { D2Descriptor d; d.histogram = std::move(h); return d; };
  const std::vector<D2Descriptor> collection{histogram({0, 0, 1, 0}), histogram({1, 0, 0, 0}),
                                             histogram({0.5f, 0.5f, 0, 0}), histogram({1, 0, 0, 0})};
  const auto hits = rank_d2(histogram({1, 0, 0, 0}), collection, options(3, 0));
  REQUIRE(hits.size() == 3);
  REQUIRE(hits[0].index == 1);
  REQUIRE(hits[1].index == 3);
  REQUIRE(hits[2].index == 2);
  REQUIRE(hits[0].score == 1.0);
  REQUIRE(hits[2].score == Approx(0.5));
  REQUIRE(hits[2].terms == std::array<double, 3>{});
}
