// Section 3.2.1: the sum of geodesic distance G, its range over the surface
// (exact, or the paper's search along the diameter path), and G_norm.
#include "topomatch/geodesic/geodesic_sum.hpp"

#include "topomatch/base/run_on_threads.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <map>

namespace topomatch {

double geodesic_sum(std::span<const double> dist, std::span<const double> areas) {
  assert(dist.size() == areas.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (dist[i] < unreachable) sum += dist[i] * areas[i];
  }
  return sum;
}

GSumRange exact_gsum_range(const MeshGraph& graph, const DistanceSolver& solver, unsigned threads) {
  const std::size_t n = graph.vertex_count();
  std::vector<double> g(n, 0.0);
  std::atomic<std::uint32_t> next{0};
  run_on_threads(threads, [&](unsigned) {
    std::vector<double> d(n);
    for (std::uint32_t v; (v = next.fetch_add(1)) < n;) {
      solver.distances(v, d);
      g[v] = geodesic_sum(d, graph.areas);
    }
  });
  GSumRange r;
  r.evaluations = static_cast<int>(n);
  const auto [lo, hi] = std::minmax_element(g.begin(), g.end());
  r.g_min = *lo;
  r.g_max = *hi;
  r.argmin = static_cast<std::uint32_t>(lo - g.begin());
  r.argmax = static_cast<std::uint32_t>(hi - g.begin());
  return r;
}

GSumRange approximate_gsum_range(const MeshGraph& graph, const DistanceSolver& solver, std::span<const std::uint32_t> path,
                                 std::span<const KnownGSum> known, int max_evaluations) {
  assert(!path.empty());
  GSumRange r;
  std::map<std::size_t, double> cache;  // path index -> G
  std::vector<double> d(graph.vertex_count());
  auto G = [&](std::size_t i) {
    if (auto it = cache.find(i); it != cache.end()) return it->second;
    solver.distances(path[i], d);
    ++r.evaluations;
    return cache[i] = geodesic_sum(d, graph.areas);
  };
  // Golden-section search for the minimum on integer indices [lo, hi]: one new
  // G per step, the interval shrinking by 0.618, so a 1000-vertex path needs ~15.
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  std::size_t lo = 0, hi = path.size() - 1;
  auto budget_left = [&] { return r.evaluations < max_evaluations; };
  if (hi > lo) {
    std::size_t a = hi - static_cast<std::size_t>(std::llround(phi * static_cast<double>(hi - lo)));
    std::size_t b = lo + static_cast<std::size_t>(std::llround(phi * static_cast<double>(hi - lo)));
    while (hi - lo > 2 && budget_left()) {
      if (a >= b) {
        a = lo + (hi - lo) / 3;
        b = hi - (hi - lo) / 3;
        if (a >= b) break;
      }
      const double ga = G(a);
      if (!budget_left()) break;
      const double gb = G(b);
      if (ga <= gb) {
        hi = b;
        b = a;
        a = hi - static_cast<std::size_t>(std::llround(phi * static_cast<double>(hi - lo)));
      } else {
        lo = a;
        a = b;
        b = lo + static_cast<std::size_t>(std::llround(phi * static_cast<double>(hi - lo)));
      }
    }
    for (std::size_t i = lo; i <= hi && budget_left(); ++i) G(i);
  } else {
    G(0);
  }
  r.g_min = unreachable;
  r.g_max = -unreachable;
  auto consider = [&](std::uint32_t v, double g) {
    if (g < r.g_min) r.g_min = g, r.argmin = v;
    if (g > r.g_max) r.g_max = g, r.argmax = v;
  };
  for (const auto& [i, g] : cache) consider(path[i], g);
  for (const auto& k : known) consider(k.vertex, k.g);
  return r;
}

double g_norm(double g, const GSumRange& range) noexcept {
  const double span = range.g_max - range.g_min;
  if (!(span > 0.0)) return 0.0;
  return std::clamp((g - range.g_min) / span, 0.0, 1.0);
}

}  // namespace topomatch
