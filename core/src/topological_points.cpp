// Section 3.1: the Level Set Diagram sweep and the depth-first check that
// filters its saddles (cases A, B, C of figure 1). See docs/method.md for how
// the check is realised as branch significance in a split tree.
#include "topomatch/topological_points.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <numeric>

namespace topomatch {
namespace {

constexpr double infinite = std::numeric_limits<double>::infinity();

/// rank[v]: position of v in increasing (f, index) order, a strict total order.
std::vector<std::uint32_t> sweep_ranks(std::span<const double> f, std::vector<std::uint32_t>& order) {
  const std::size_t n = f.size();
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return f[a] < f[b] || (f[a] == f[b] && a < b); });
  std::vector<std::uint32_t> rank(n);
  for (std::uint32_t i = 0; i < n; ++i) rank[order[i]] = i;
  return rank;
}

struct Arcs {
  int upper = 0;
  int lower = 0;
};

/// Number of maximal runs of upper and of lower neighbours in v's link.
Arcs link_arcs(const MeshGraph& g, std::span<const std::uint32_t> rank, std::uint32_t v) {
  const auto ring = g.ring(v);
  Arcs arcs;
  const std::size_t m = ring.size();
  if (m == 0) return arcs;
  const bool open = g.on_boundary[v] != 0;
  auto up = [&](std::size_t k) { return rank[ring[k]] > rank[v]; };
  for (std::size_t k = 0; k < m; ++k) {
    const bool cur = up(k);
    const bool starts_run = open ? (k == 0 || up(k - 1) != cur) : (up((k + m - 1) % m) != cur);
    if (starts_run) (cur ? arcs.upper : arcs.lower) += 1;
  }
  if (!open) {
    // A closed ring that is all upper or all lower has no transitions.
    if (arcs.upper == 0 && arcs.lower == 0) (up(0) ? arcs.upper : arcs.lower) = 1;
  }
  return arcs;
}

class UnionFind {
public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void attach(std::uint32_t child_root, std::uint32_t root) { parent_[child_root] = root; }

private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace

std::vector<CriticalPoint> topological_points(const MeshGraph& graph, std::span<const double> f, std::uint32_t source,
                                              const BranchThresholds& thresholds) {
  const std::size_t n = graph.vertex_count();
  assert(f.size() == n && source < n);
  std::vector<std::uint32_t> order;
  const auto rank = sweep_ranks(f, order);

  // Top-down sweep: the swept set {f >= current} is what lies beyond the
  // waterfront. Each component remembers the maximum it grew from (its
  // protrusion's tip) and its area.
  UnionFind uf(n);
  std::vector<std::uint32_t> birth(n, 0);
  std::vector<double> area(n, 0.0);
  std::vector<std::uint8_t> swept(n, 0);
  std::vector<CriticalPoint> saddles;     // one entry per significant join or handle
  std::vector<CriticalPoint> maxima;
  std::vector<std::uint32_t> roots;

  for (std::size_t i = n; i-- > 0;) {
    const std::uint32_t v = order[i];
    roots.clear();
    for (std::uint32_t u : graph.ring(v)) {
      if (!swept[u]) continue;
      const std::uint32_t r = uf.find(u);
      if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
    }
    swept[v] = 1;
    if (roots.empty()) {  // a waterfront closes here: a candidate tip
      birth[v] = v;
      area[v] = graph.areas[v];
      continue;
    }
    // Elder rule: the protrusion with the highest tip survives the join.
    std::sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) { return rank[birth[a]] > rank[birth[b]]; });
    const std::uint32_t elder = roots.front();
    CriticalPoint saddle{PointKind::saddle, v, 0.0, 0.0, false};
    bool significant = false;
    for (std::size_t k = 1; k < roots.size(); ++k) {
      const std::uint32_t r = roots[k];
      const double length = f[birth[r]] - f[v];
      // Case A needs a real protrusion beyond this front; cases B and C (no or
      // too little surface beyond it) fold it into the elder front.
      if (length >= thresholds.min_length && area[r] >= thresholds.min_area) {
        maxima.push_back({PointKind::maximum, birth[r], length, area[r], false});
        significant = true;
        saddle.branch_length = std::max(saddle.branch_length, length);
        saddle.branch_area = std::max(saddle.branch_area, area[r]);
      }
      uf.attach(r, elder);
      area[elder] += area[r];
    }
    uf.attach(v, elder);
    area[elder] += graph.areas[v];
    // A link with more upper arcs than distinct components beyond the front:
    // the waterfront meets itself around a handle. Boundary vertices are left
    // out: their open links make such counts describe holes, not handles.
    const Arcs arcs = link_arcs(graph, rank, v);
    const bool handle = !graph.on_boundary[v] && arcs.upper > static_cast<int>(roots.size());
    if (handle) {
      saddle.handle = true;
      saddle.branch_length = infinite;
      saddle.branch_area = infinite;
    }
    if (significant || handle) saddles.push_back(saddle);
  }

  std::vector<CriticalPoint> points = std::move(saddles);
  // The last surviving component grew from the global maximum of f.
  const std::uint32_t top = order.back();
  points.push_back({PointKind::maximum, top, infinite, infinite, false});
  if (source != top) points.push_back({PointKind::maximum, source, infinite, infinite, false});
  points.insert(points.end(), maxima.begin(), maxima.end());
  std::sort(points.begin(), points.end(), [](const CriticalPoint& a, const CriticalPoint& b) { return a.vertex < b.vertex; });
  return points;
}

std::vector<CriticalPoint> plain_lsd_points(const MeshGraph& graph, std::span<const double> f) {
  const std::size_t n = graph.vertex_count();
  assert(f.size() == n);
  std::vector<std::uint32_t> order;
  const auto rank = sweep_ranks(f, order);
  std::vector<CriticalPoint> points;
  for (std::uint32_t v = 0; v < n; ++v) {
    const Arcs arcs = link_arcs(graph, rank, v);
    if (arcs.lower == 0 || arcs.upper == 0) {
      points.push_back({PointKind::maximum, v, 0.0, 0.0, false});
    } else if (arcs.upper >= 2 || arcs.lower >= 2) {
      points.push_back({PointKind::saddle, v, 0.0, 0.0, false});
    }
  }
  return points;
}

}  // namespace topomatch
