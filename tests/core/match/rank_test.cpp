#include "topomatch/match/rank.hpp"

#include <catch2/catch.hpp>

#include <cmath>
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
  REQUIRE(hits[2].terms == TermScores{});
}

namespace {

/// A spectral signature that differs from others only in its HKS
/// distribution, every value `hks`: the fused distance of two is then
/// |hks_a - hks_b| / c.hks / 3.
SpectralSignature flat_signature(float hks) {
  SpectralSignature s;
  for (int i = 1; i <= 60; ++i) {
    s.log_spectrum.push_back(std::log(10.0f * static_cast<float>(i)));
    if (i <= 30) s.eigenvalues.push_back(10.0f * static_cast<float>(i));
  }
  s.hks.assign(48, hks);
  return s;
}

}  // namespace

TEST_CASE("rank_spectral expands the query by its nearest entry, a stored copy keeps score 1", "[core][rank]") {
  const auto q = flat_signature(0.0f);
  // x1 is nearer the query than x2, x2 nearer the query's nearest entry n.
  const std::vector<SpectralSignature> collection{flat_signature(-0.15f), flat_signature(0.1f), flat_signature(0.2f),
                                                  flat_signature(0.0f)};
  RankOptions o;
  o.k = 0;
  const SpectralCalibration& c = o.spectral;
  const auto distance = [&](const SpectralSignature& a, const SpectralSignature& b) { return spectral_scores(a, b, c).distance; };

  const auto n = spectral_neighbour(q, SpectralCollection(collection), o);
  REQUIRE(n);
  CHECK(n->index == 1);  // the copy (index 3) is at distance 0 and skipped
  CHECK(n->distance == Approx(distance(q, collection[1])));

  const auto expanded = rank_spectral(q, collection, o);
  REQUIRE(expanded.size() == 4);
  CHECK(expanded[0].index == 3);
  CHECK(expanded[0].score == 1.0);
  CHECK(expanded[1].index == 1);
  CHECK(expanded[2].index == 2);
  CHECK(expanded[3].index == 0);
  for (const RankedHit& h : expanded) {
    const SpectralScores direct = spectral_scores(q, collection[h.index], c);
    CHECK(h.direct == direct.score);
    CHECK(h.terms[2] == direct.hks);
    if (h.index != 3)
      CHECK(h.score ==
            Approx(std::exp(-0.5 * (direct.distance + distance(collection[1], collection[h.index])) / c.tau)).epsilon(1e-12));
  }

  o.expand = false;
  const auto plain = rank_spectral(q, collection, o);
  REQUIRE(plain.size() == 4);
  CHECK(plain[0].index == 3);
  CHECK(plain[1].index == 1);
  CHECK(plain[2].index == 0);  // x1 before x2 by the query alone
  CHECK(plain[3].index == 2);
  for (const RankedHit& h : plain) CHECK(h.score == h.direct);
  // Over a collection in two parts (as the index ranks its segments), the same.
  o.expand = true;
  SpectralCollection parts;
  parts.append(std::span(collection).first(2));
  parts.append(std::span(collection).subspan(2));
  const auto with = rank_spectral(q, parts, o);
  REQUIRE(with.size() == expanded.size());
  for (std::size_t i = 0; i < with.size(); ++i) {
    CHECK(with[i].index == expanded[i].index);
    CHECK(with[i].score == expanded[i].score);
  }
  // The k best alone, the same list (the bound that spares comparisons is
  // exercised by the 5,000-model case below).
  o.k = 2;
  const auto top = rank_spectral(q, collection, o);
  REQUIRE(top.size() == 2);
  CHECK(top[0].index == expanded[0].index);
  CHECK(top[1].index == expanded[1].index);
  CHECK(top[1].score == expanded[1].score);
  o.k = 0;

  // Nothing but copies of the query: no neighbour, every score the direct one.
  const std::vector<SpectralSignature> copies{flat_signature(0.0f), flat_signature(0.0f)};
  CHECK_FALSE(spectral_neighbour(q, SpectralCollection(copies), o));
  for (const RankedHit& h : rank_spectral(q, copies, o)) CHECK(h.score == 1.0);

  // A near copy (a mesh written out and read back differs by rounding) is
  // the query too: not the neighbour, first, at its direct score.
  std::vector<SpectralSignature> near = collection;
  near[3].hks[0] += 1e-5f;
  const double tiny = distance(q, near[3]);
  REQUIRE(tiny > 0.0);
  REQUIRE(tiny <= spectral_copy_distance);
  const auto with_near = rank_spectral(q, near, o);
  REQUIRE(spectral_neighbour(q, SpectralCollection(near), o)->index == 1);
  CHECK(with_near[0].index == 3);
  CHECK(with_near[0].score == Approx(std::exp(-0.5 * tiny / c.tau)).epsilon(1e-15));
  CHECK(with_near[0].score > with_near[0].direct);
  CHECK(with_near[0].score < 1.0);
  for (std::size_t i = 1; i < with_near.size(); ++i) CHECK(with_near[i].index == expanded[i].index);
}

TEST_CASE("rank_spectral expanded: signatures of other lengths are never pruned away", "[core][rank]") {
  // The fused distance compares over the shorter vector, so among unequal
  // lengths it is no metric and the triangle bound does not hold: a
  // neighbour with half the log spectrum, x equal to the query on that half
  // and far on the rest.
  const SpectralSignature q = flat_signature(0.0f);
  SpectralSignature n = flat_signature(0.01f);
  n.log_spectrum.resize(30);
  SpectralSignature x = q;
  for (std::size_t i = 30; i < x.log_spectrum.size(); ++i) x.log_spectrum[i] += 0.38f;
  const SpectralSignature y = flat_signature(0.2f);
  // y before x: when x is reached the k = 2 list is full, and the bound
  // (D(q, x) + |D(q, x) - D(q, n)|) / 2 would put x below y, which it is not.
  const std::vector<SpectralSignature> collection{n, y, x};
  const SpectralCalibration c;
  const double dqx = spectral_distance(q, x, c), dnx = spectral_distance(n, x, c), dqn = spectral_distance(q, n, c);
  const double dy = 0.5 * (spectral_distance(q, y, c) + spectral_distance(n, y, c));
  REQUIRE(0.5 * (dqx + dnx) < dy);
  REQUIRE(0.5 * (dqx + std::fabs(dqx - dqn)) > dy);
  RankOptions all;
  all.k = 0;
  const auto whole = rank_spectral(q, collection, all);
  RankOptions two;
  two.k = 2;
  const auto top = rank_spectral(q, collection, two);
  REQUIRE(whole.size() == 3);
  REQUIRE(top.size() == 2);
  CHECK(top[0].index == whole[0].index);
  CHECK(top[1].index == whole[1].index);
  CHECK(top[1].index == 2);  // x
}

namespace {

/// Ranking collection[q] with k = 25, on one thread and on two (pruned by
/// the expansion's bound), gives the whole unpruned list cut at 25.
void require_top_k_is_the_cut(const std::vector<SpectralSignature>& collection, std::size_t q) {
  const SpectralSignature query = collection[q];
  RankOptions all;
  all.k = 0;
  all.threads = 1;
  const auto whole = rank_spectral(query, collection, all);
  require_ordered(whole);
  CHECK(whole[0].index == q);
  for (const unsigned threads : {1u, 2u}) {
    RankOptions o;
    o.k = 25;
    o.threads = threads;
    const auto top = rank_spectral(query, collection, o);
    REQUIRE(top.size() == 25);
    for (std::size_t i = 0; i < top.size(); ++i) {
      CHECK(top[i].index == whole[i].index);
      CHECK(top[i].score == whole[i].score);
    }
  }
}

}  // namespace

TEST_CASE("rank_spectral expanded: top k on one thread and on two equals the whole list cut", "[core][rank]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<SpectralSignature> collection;
  for (int i = 0; i < 5000; ++i) {
    auto s = flat_signature(u(rng));
    for (float& x : s.log_spectrum) x += 0.05f * u(rng);
    for (float& x : s.hks) x += 0.1f * u(rng);
    collection.push_back(std::move(s));
  }
  require_top_k_is_the_cut(collection, 17);
}

TEST_CASE("rank_spectral expanded: every copy within spectral_copy_distance comes before every other entry",
          "[core][rank]") {
  // A copy near the threshold against a neighbour and an entry just beyond
  // it: their expanded distances (d + D(n, x)) / 2 are below the copy's d.
  const SpectralCalibration c;
  const auto at = [&](double d) { return flat_signature(static_cast<float>(d * 3.0 * c.hks)); };
  const SpectralSignature q = at(0.0);
  const std::vector<SpectralSignature> collection{at(1.5e-4), at(1.64e-4), at(9e-5), at(0.0)};
  RankOptions o;
  o.k = 0;
  const auto hits = rank_spectral(q, collection, o);
  REQUIRE(hits.size() == 4);
  CHECK(hits[0].index == 3);  // the exact copy, at 1
  CHECK(hits[0].score == 1.0);
  CHECK(hits[1].index == 2);  // the copy at 9e-5
  CHECK(hits[2].index == 0);  // the neighbour
  CHECK(hits[3].index == 1);
}

namespace {

/// flat_signature(hks) with an affine copy whose HKS values are all `affine`
/// (its spectrum the same for everyone): D_affine of two is
/// |affine_a - affine_b| / c.hks / 3.
SpectralSignature flat_affine(float hks, float affine) {
  SpectralSignature s = flat_signature(hks);
  for (int i = 1; i <= 30; ++i) {
    s.affine_log_spectrum.push_back(std::log(12.0f * static_cast<float>(i)));
    s.affine_eigenvalues.push_back(12.0f * static_cast<float>(i));
  }
  s.affine_hks.assign(48, affine);
  return s;
}

}  // namespace

TEST_CASE("rank_spectral expanded: with affine copies the bound still never prunes a better entry", "[core][rank]") {
  // n is the query's neighbour by its canonical copy and far by its affine
  // one; x is far from the query in both but an affine twin of n, so
  // D'(x) = (D(q, x) + 0) / 2. The bound of the canonical copies alone,
  // (D(q, x) + |D(q, x) - D(q, n)|) / 2, would put x below y, which it is not.
  const SpectralSignature q = flat_affine(0.0f, 0.0f);
  const SpectralSignature n = flat_affine(0.01f, 1.0f);
  const SpectralSignature y = flat_affine(0.5f, 5.0f);
  const SpectralSignature x = flat_affine(0.6f, 1.0f);
  const std::vector<SpectralSignature> collection{n, y, x};
  const SpectralCalibration c;
  const double dqx = spectral_distance(q, x, c), dnx = spectral_distance(n, x, c), dqn = spectral_distance(q, n, c);
  const double dy = 0.5 * (spectral_distance(q, y, c) + spectral_distance(n, y, c));
  REQUIRE(dnx == 0.0);
  REQUIRE(0.5 * (dqx + dnx) < dy);
  REQUIRE(0.5 * (dqx + std::fabs(dqx - dqn)) > dy);
  RankOptions two;
  two.k = 2;
  two.threads = 1;
  const auto top = rank_spectral(q, collection, two);
  REQUIRE(top.size() == 2);
  CHECK(top[0].index == 0);  // n
  CHECK(top[1].index == 2);  // x
}

TEST_CASE("rank_spectral expanded with affine copies: top k on one thread and on two equals the whole list cut",
          "[core][rank]") {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<SpectralSignature> collection;
  for (int i = 0; i < 5000; ++i) {
    auto s = flat_affine(u(rng), u(rng));
    for (float& x : s.log_spectrum) x += 0.05f * u(rng);
    for (float& x : s.hks) x += 0.1f * u(rng);
    for (float& x : s.affine_hks) x += 0.1f * u(rng);
    if (i % 7 == 3) {  // some without an affine copy
      s.affine_log_spectrum.clear();
      s.affine_eigenvalues.clear();
      s.affine_hks.clear();
    }
    collection.push_back(std::move(s));
  }
  require_top_k_is_the_cut(collection, 17);  // a query with an affine copy
  require_top_k_is_the_cut(collection, 3);   // and one without
}

namespace {

SpectralSignature with_shape(SpectralSignature s, float level) {
  s.shape.assign(shape_harmonic_floats, level);
  return s;
}

std::vector<std::size_t> order_of(const std::vector<RankedHit>& hits) {
  std::vector<std::size_t> out;
  for (const RankedHit& h : hits) out.push_back(h.index);
  return out;
}

}  // namespace

TEST_CASE("shape gate: shut for a query with near-isometric neighbours, open for a flat neighbourhood, never "
          "lowering a distance",
          "[core][rank][shape]") {
  const ShapeFusion f;
  const SpectralCalibration c;
  CHECK_FALSE(shape_gate(f.tight, 1.0, f, c).open());           // near-isometric neighbours
  CHECK_FALSE(shape_gate(0.9, 0.9 / f.tight_ratio, f, c).open());  // far, but far nearer than the median
  const ShapeGate open = shape_gate(f.flat, f.flat / f.flat_ratio, f, c);
  REQUIRE(open.open());
  CHECK(open.threshold == Approx(f.narrow));
  CHECK(open.scale == Approx(f.weight / c.shape));
  const ShapeGate half = shape_gate(0.5 * (f.tight + f.flat), 1.0, f, c);
  CHECK(half.threshold == Approx(0.5 * (f.wide + f.narrow)));
  CHECK(half.scale == Approx(0.5 * f.weight / c.shape));
  ShapeFusion off = f;
  off.enabled = false;
  CHECK_FALSE(shape_gate(1.0, 1.0, off, c).open());
  for (const double d : {0.0, 0.1, f.narrow, 0.3, 0.5, 2.0}) {
    CHECK(open(d, 10.0) >= d);
    if (d <= open.threshold) CHECK(open(d, 10.0) == d);
  }
  CHECK(open(1.0, 10.0) == Approx(1.0 + open.scale * 10.0));
}

TEST_CASE("rank_spectral: the shape term orders a flat neighbourhood and leaves near-isometric entries first",
          "[core][rank][shape]") {
  const auto q = with_shape(flat_signature(0.0f), 0.0f);
  std::vector<SpectralSignature> collection;
  // Nine entries at spectral distances 0.61 .. 0.78 whose shapes come nearer
  // as they go farther; one near-isometric entry (0.1) of the farthest shape;
  // a stored copy of the query.
  for (int i = 0; i < 9; ++i)
    collection.push_back(with_shape(flat_signature(0.30f + 0.01f * static_cast<float>(i)), 0.1f * static_cast<float>(9 - i) / 9.0f));
  collection.push_back(with_shape(flat_signature(0.05f), 1.0f));
  collection.push_back(q);
  RankOptions o;
  o.k = 0;
  o.expand = false;
  RankOptions spectral_only = o;
  spectral_only.shape.enabled = false;
  const auto by_spectrum = order_of(rank_spectral(q, collection, spectral_only));
  CHECK(by_spectrum == std::vector<std::size_t>{10, 9, 0, 1, 2, 3, 4, 5, 6, 7, 8});
  const auto hits = rank_spectral(q, collection, o);
  CHECK(order_of(hits) == std::vector<std::size_t>{10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0});
  CHECK(hits[0].score == 1.0);
  // The shape's own score is shown as a term, exp(-(d / c) / tau).
  const SpectralCalibration& c = o.spectral;
  CHECK(hits[2].terms[3] == Approx(std::exp(-(shape_distance(q.shape, collection[8].shape) / c.shape) / c.tau)));
  CHECK(hits[2].direct == Approx(hits[2].score));
  // Expanded, the near-isometric entry is still ahead of the flat ones.
  o.expand = true;
  const auto expanded = order_of(rank_spectral(q, collection, o));
  CHECK(expanded[0] == 10);
  CHECK(expanded[1] == 9);

  // A query with seven near-isometric entries keeps the spectral order,
  // whatever their shapes say.
  std::vector<SpectralSignature> poses;
  for (int i = 0; i < 8; ++i)
    poses.push_back(with_shape(flat_signature(0.01f * static_cast<float>(i + 1)), 0.1f * static_cast<float>(8 - i)));
  for (int i = 0; i < 4; ++i) poses.push_back(with_shape(flat_signature(0.5f + 0.1f * static_cast<float>(i)), 0.0f));
  spectral_only.expand = o.expand = true;
  CHECK(order_of(rank_spectral(q, poses, o)) == order_of(rank_spectral(q, poses, spectral_only)));
}
