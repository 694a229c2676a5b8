// Scoring topological points against a generated creature's ground truth, the
// way Table 3 of the paper counts them: captured, incorrect, missing, redundant.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/geodesic/dijkstra_distance.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <string>
#include <vector>

namespace topomatch::testing {

/// Which truth features must be found, and how near (docs/method.md):
/// - every limb tip needs a local maximum point within `tip_tol` x its
///   limb length (geodesic);
/// - every junction needs a saddle within `junction_tol` x its limb
///   length of its fillet (FeaturePoint::fillet), except the junction of the limb holding the sweep's source and
///   the junction the waterfront reaches last (largest distance from the
///   source): the body above that one grows from its limb, nothing splits;
/// - a point is redundant when it is near a feature another point already
///   captured, incorrect when it is near none.
struct Table3 {
  int total = 0;       ///< truth features that must be found
  int captured = 0;    ///< points registered near a required feature (first per feature)
  int incorrect = 0;
  int missing = 0;
  int redundant = 0;
  int tips = 0, tips_found = 0;
  int junctions = 0, junctions_found = 0;
  int shapes = 0, shapes_complete = 0;  ///< creatures scored; those with no required feature missing
  void add(const Table3& o) {
    shapes += o.shapes, shapes_complete += o.shapes_complete;
    total += o.total, captured += o.captured, incorrect += o.incorrect, missing += o.missing, redundant += o.redundant;
    tips += o.tips, tips_found += o.tips_found, junctions += o.junctions, junctions_found += o.junctions_found;
  }
};


/// Edge-graph distance from the nearest of `seeds` to every vertex.
inline std::vector<double> distances_from_set(const MeshGraph& g, const std::vector<std::uint32_t>& seeds) {
  std::vector<double> dist(g.vertex_count(), unreachable);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (auto s : seeds) dist[s] = 0.0, heap.emplace(0.0, s);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    const auto ring = g.ring(v);
    const auto lengths = g.ring_lengths(v);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      if (d + lengths[k] < dist[ring[k]]) dist[ring[k]] = d + lengths[k], heap.emplace(dist[ring[k]], ring[k]);
    }
  }
  return dist;
}

inline Table3 score(const Mesh& mesh, const ShapeTruth& truth, const Descriptor& d, double tip_tol, double junction_tol) {
  const MeshGraph g = mesh_graph(mesh);
  const DijkstraDistance solver(g);
  struct Feature {
    PointKind kind;
    std::vector<double> dist;
    double tolerance;
    bool required;
    bool found = false;
  };
  std::vector<Feature> features;
  // The sweep's source and target are the two points registered with f = 0
  // and f = diameter; find them by their distance from each tip instead.
  std::vector<std::vector<double>> tip_dist;
  for (const auto& t : truth.tips) tip_dist.push_back(solver.distances(t.vertex));
  auto limb_holds = [&](int limb, std::uint32_t v) {
    for (std::size_t i = 0; i < truth.tips.size(); ++i) {
      if (truth.tips[i].limb == limb && tip_dist[i][v] < truth.tips[i].limb_length) return true;
    }
    return false;
  };
  // The two diameter ends are the maxima with the largest mutual distance;
  // the descriptor registers both, with infinite persistence.
  std::uint32_t source = 0, target = 0;
  {
    double best = -1;
    std::vector<std::uint32_t> maxima;
    for (const auto& p : d.points)
      if (p.kind == PointKind::maximum) maxima.push_back(p.vertex);
    for (auto a : maxima) {
      const auto da = solver.distances(a);
      for (auto b : maxima)
        if (da[b] > best) best = da[b], source = a, target = b;
    }
  }
  for (std::size_t i = 0; i < truth.tips.size(); ++i) {
    features.push_back({PointKind::maximum, tip_dist[i], tip_tol * truth.tips[i].limb_length, true});
  }
  // Exempt: the source limb's junction, and the junction the waterfront
  // reaches last among the others (largest f): the body region above it grows
  // from that limb, so nothing splits there.
  (void)target;
  const auto f = solver.distances(source);
  int last = -1;
  for (std::size_t i = 0; i < truth.junctions.size(); ++i) {
    const auto& j = truth.junctions[i];
    if (limb_holds(j.limb, source)) continue;
    if (last < 0 || f[j.vertex] > f[truth.junctions[static_cast<std::size_t>(last)].vertex]) last = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < truth.junctions.size(); ++i) {
    const auto& j = truth.junctions[i];
    const bool exempt = limb_holds(j.limb, source) || static_cast<int>(i) == last;
    features.push_back({PointKind::saddle, j.fillet.empty() ? solver.distances(j.vertex) : distances_from_set(g, j.fillet),
                        junction_tol * j.limb_length, !exempt});
  }
  Table3 t;
  for (const auto& f : features) {
    t.total += f.required;
    if (f.kind == PointKind::maximum) t.tips += 1;
    else t.junctions += f.required;
  }
  // Greedy matching by distance: each required feature takes its nearest
  // free point of its kind within tolerance; leftover points are redundant
  // when near some feature, incorrect otherwise.
  struct Pair {
    double dist;
    std::size_t point, feature;
  };
  std::vector<Pair> pairs;
  for (std::size_t pi = 0; pi < d.points.size(); ++pi) {
    for (std::size_t fi = 0; fi < features.size(); ++fi) {
      const auto& f = features[fi];
      const double dist = f.dist[d.points[pi].vertex];
      if (f.kind == d.points[pi].kind && dist <= f.tolerance) pairs.push_back({dist, pi, fi});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.dist < b.dist; });
  std::vector<std::uint8_t> used(d.points.size(), 0), near_any(d.points.size(), 0);
  for (const auto& pr : pairs) {
    near_any[pr.point] = 1;
    auto& f = features[pr.feature];
    if (used[pr.point] || f.found || !f.required) continue;
    f.found = true;
    used[pr.point] = 1;
    ++t.captured;
    if (f.kind == PointKind::maximum) ++t.tips_found;
    else ++t.junctions_found;
  }
  for (std::size_t pi = 0; pi < d.points.size(); ++pi) {
    if (used[pi]) continue;
    if (near_any[pi]) ++t.redundant;
    else ++t.incorrect;
  }
  for (const auto& f : features) t.missing += f.required && !f.found;
  t.shapes = 1;
  t.shapes_complete = t.missing == 0;
  return t;
}

}  // namespace topomatch::testing
