// Matching speed: one comparison at about 20 topological points per model
// (target median < 5 us) and ranking 10,000 stored signatures (target
// < 15 ms), for the paper's Sim_model and the spectral method. Synthetic
// signatures with the point mix of real models (about 60% maxima), 20
// curvature bands as in the paper, 60 eigenvalues.
#include "topomatch/match/diffusion.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

namespace {

using namespace topomatch;

Signature synthetic_signature(std::mt19937_64& rng, std::size_t points) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Descriptor d;
  d.options.bands = 20;
  for (std::size_t i = 0; i < points; ++i) {
    TopoPoint p;
    p.kind = i * 5 < points * 3 ? PointKind::maximum : PointKind::saddle;
    p.g_norm = unit(rng);
    p.curvature.resize(20);
    for (auto& c : p.curvature) c = unit(rng);
    d.points.push_back(p);
  }
  return signature(d);
}

std::vector<Signature> collection(std::size_t models, std::size_t points, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Signature> out;
  out.reserve(models);
  // Real collections vary in size around the mean: +-50%.
  for (std::size_t i = 0; i < models; ++i) out.push_back(synthetic_signature(rng, points / 2 + rng() % (points + 1)));
  return out;
}

void BM_match_pair(benchmark::State& state) {
  const auto points = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(1);
  std::vector<Signature> pool;
  for (int i = 0; i < 64; ++i) pool.push_back(synthetic_signature(rng, points));
  std::size_t i = 0;
  for (auto _ : state) {
    const ModelMatch m = model_similarity(pool[i % 64], pool[(i * 7 + 1) % 64]);
    benchmark::DoNotOptimize(m.score);
    ++i;
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_match_pair)->Arg(10)->Arg(20)->Arg(60)->Unit(benchmark::kMicrosecond);

void BM_rank_10000(benchmark::State& state) {
  const auto stored = collection(10'000, 20, 2);
  const auto queries = collection(16, 20, 3);
  RankOptions options;
  options.k = 10;
  options.threads = static_cast<unsigned>(state.range(0));
  std::size_t q = 0;
  for (auto _ : state) {
    auto hits = rank(queries[q++ % queries.size()], stored, options);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_rank_10000)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_rank_d2_10000(benchmark::State& state) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<D2Descriptor> stored(10'000);
  for (auto& d : stored) {
    d.histogram.resize(64);
    for (auto& x : d.histogram) x = unit(rng) / 32.0f;
  }
  RankOptions options;
  options.k = 10;
  options.threads = 2;
  for (auto _ : state) {
    auto hits = rank_d2(stored[17], stored, options);
    benchmark::DoNotOptimize(hits.data());
  }
}
BENCHMARK(BM_rank_d2_10000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Eigenvalues growing like Weyl's law (about 4 pi i / area) with noise, HKS
/// quantiles and point signatures of the magnitudes real models have, for
/// both copies.
SpectralSignature synthetic_spectral(std::mt19937_64& rng, std::size_t points) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SpectralDescriptor s;
  Descriptor topo;
  for (std::size_t i = 0; i < 60; ++i)
    s.eigenvalues.push_back(static_cast<float>(12.566 * static_cast<double>(i + 1) * (0.8 + 0.4 * unit(rng))));
  std::sort(s.eigenvalues.begin(), s.eigenvalues.end());
  for (std::size_t i = 0; i < hks_distribution_times.size() * hks_quantiles; ++i)
    s.hks_distribution.push_back(static_cast<float>(0.5 + unit(rng)));
  // The affine copy's drawn the same way: independent of the canonical
  // terms, so that neither copy wins most pairs (the early exit of
  // spectral_distance spares little; real pairs are mostly nearer canonically).
  for (std::size_t i = 0; i < affine_eigenpairs; ++i)
    s.affine_eigenvalues.push_back(static_cast<float>(12.566 * static_cast<double>(i + 1) * (0.8 + 0.4 * unit(rng))));
  std::sort(s.affine_eigenvalues.begin(), s.affine_eigenvalues.end());
  for (std::size_t i = 0; i < hks_distribution_times.size() * hks_quantiles; ++i)
    s.affine_hks_distribution.push_back(static_cast<float>(0.5 + unit(rng)));
  // The shape term, both halves: what every ranked pair may compare.
  for (std::size_t i = 0; i < shape_harmonic_floats; ++i) s.shape_harmonics.push_back(static_cast<float>(unit(rng)));
  for (std::size_t i = 0; i < light_field_floats; ++i) s.light_field.push_back(static_cast<float>(unit(rng)));
  for (std::size_t i = 0; i < points; ++i) {
    TopoPoint p;
    p.kind = i * 5 < points * 3 ? PointKind::maximum : PointKind::saddle;
    topo.points.push_back(p);
    std::array<float, point_hks_times.size()> h{};
    for (auto& x : h) x = static_cast<float>(unit(rng));
    s.point_hks.push_back(h);
  }
  return spectral_signature(s, topo);
}

std::vector<SpectralSignature> spectral_collection(std::size_t models, std::size_t points, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<SpectralSignature> out;
  out.reserve(models);
  for (std::size_t i = 0; i < models; ++i) out.push_back(synthetic_spectral(rng, points / 2 + rng() % (points + 1)));
  return out;
}

/// What ranking computes per stored model: the three global terms.
void BM_spectral_pair(benchmark::State& state) {
  const auto pool = spectral_collection(64, 20, 5);
  std::size_t i = 0;
  for (auto _ : state) {
    const SpectralScores s = spectral_scores(pool[i % 64], pool[(i * 7 + 1) % 64]);
    benchmark::DoNotOptimize(s.score);
    ++i;
  }
}
BENCHMARK(BM_spectral_pair)->Unit(benchmark::kMicrosecond);

/// What a shown result adds: the points matched on their signatures.
void BM_spectral_points_match(benchmark::State& state) {
  const auto points = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(6);
  std::vector<SpectralSignature> pool;
  for (int i = 0; i < 64; ++i) pool.push_back(synthetic_spectral(rng, points));
  std::size_t i = 0;
  for (auto _ : state) {
    const PointsMatch m = spectral_points_match(pool[i % 64], pool[(i * 7 + 1) % 64]);
    benchmark::DoNotOptimize(m.score);
    ++i;
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_spectral_points_match)->Arg(10)->Arg(20)->Arg(60)->Unit(benchmark::kMicrosecond);

/// The shape term of one pair: 256 harmonics by L1, and the light fields'
/// 10 x 10 view distances and 60 rotations.
void BM_shape_distance(benchmark::State& state) {
  const auto pool = spectral_collection(64, 20, 9);
  std::size_t i = 0;
  for (auto _ : state) {
    const double d = shape_distance(pool[i % 64].shape, pool[(i * 7 + 1) % 64].shape);
    benchmark::DoNotOptimize(d);
    ++i;
  }
}
BENCHMARK(BM_shape_distance)->Unit(benchmark::kMicrosecond);

/// Arg 0: threads; arg 1: query expansion (the product's default) on or off.
void BM_rank_spectral_10000(benchmark::State& state) {
  const auto stored = spectral_collection(10'000, 20, 7);
  const auto queries = spectral_collection(16, 20, 8);
  RankOptions options;
  options.k = 10;
  options.threads = static_cast<unsigned>(state.range(0));
  options.expand = state.range(1) != 0;
  std::size_t q = 0;
  for (auto _ : state) {
    auto hits = rank_spectral(queries[q++ % queries.size()], stored, options);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["expand"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_rank_spectral_10000)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// A graph of `nodes` models, each listing 7 random others by each view at
/// random distances, half of them with an open shape gate: the walk's cost
/// depends on the lists' shape, not on what the models are.
DiffusionGraph random_graph(std::size_t nodes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> distance(0.1f, 1.0f);
  DiffusionGraph g;
  const auto list = [&] {
    std::vector<GraphEdge> out;
    for (int i = 0; i < 7; ++i) out.push_back({static_cast<std::uint32_t>(rng() % nodes), distance(rng)});
    std::sort(out.begin(), out.end(), [](const GraphEdge& a, const GraphEdge& b) { return a.distance < b.distance; });
    return out;
  };
  for (std::size_t i = 0; i < nodes; ++i)
    g.set(static_cast<std::uint32_t>(i), Neighbourhood{list(), list(), (i % 2) ? 1.0 : 0.0});
  return g;
}

/// A query's walk alone (diffuse, k = 10 results): bounded by reach, so
/// about the same at 10,000 and at 200,000 nodes.
void BM_diffuse(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  const DiffusionGraph g = random_graph(nodes, 11);
  std::mt19937_64 rng(12);
  std::vector<Neighbourhood> queries;
  for (int q = 0; q < 16; ++q) queries.push_back(g.neighbourhood(static_cast<std::uint32_t>(rng() % nodes)));
  std::size_t q = 0;
  for (auto _ : state) {
    auto hits = diffuse(g, queries[q++ % queries.size()], 10);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_diffuse)->Arg(10'000)->Arg(200'000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The product's ranking of 10,000 models by the collection, one thread:
/// rank_spectral's pass, the query's lists and the walk.
void BM_rank_spectral_diffused_10000(benchmark::State& state) {
  const auto stored = spectral_collection(10'000, 20, 7);
  const auto queries = spectral_collection(16, 20, 8);
  const DiffusionGraph g = random_graph(stored.size(), 13);
  const SpectralGraphView view{&g, [](std::size_t i) { return static_cast<std::uint32_t>(i); },
                               [&](std::uint32_t slot) { return &stored[slot]; }};
  RankOptions options;
  options.k = 10;
  options.threads = 1;
  std::size_t q = 0;
  const SpectralCollection collection(stored);
  for (auto _ : state) {
    auto hits = rank_spectral_diffused(queries[q++ % queries.size()], collection, view, options);
    benchmark::DoNotOptimize(hits.data());
  }
}
BENCHMARK(BM_rank_spectral_diffused_10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
