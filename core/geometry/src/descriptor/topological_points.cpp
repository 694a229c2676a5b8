// Section 3.1: the Level Set Diagram sweep and the depth-first check that
// filters its saddles (cases A, B, C of figure 1). See docs/method.md for how
// the check is realised as branch significance in a split tree.
#include "topomatch/descriptor/topological_points.hpp"

#include "topomatch/descriptor/curvature_distribution.hpp"
#include "topomatch/geodesic/dijkstra_distance.hpp"

#include <algorithm>
#include <cassert>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>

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

/// Edge-graph distances from a few seed vertices, over the vertices `allowed`
/// admits, up to `limit`: one reusable scratch (reset by what it touched),
/// so that each protrusion costs what its own size costs.
struct LocalDistances {
  std::vector<double> dist;            ///< infinite where not reached
  std::vector<std::uint32_t> touched;  ///< every vertex given a distance
  std::vector<std::uint32_t> settled;  ///< in increasing distance

  template <class Allowed>
  void run(const MeshGraph& graph, std::span<const std::pair<std::uint32_t, double>> seeds, double limit,
           Allowed&& allowed) {
    if (dist.empty()) dist.assign(graph.vertex_count(), infinite);
    for (std::uint32_t v : touched) dist[v] = infinite;
    touched.clear();
    settled.clear();
    std::vector<DijkstraEntry> entries;
    for (const auto& [v, d] : seeds) {
      if (d > limit || d >= dist[v]) continue;
      if (dist[v] == infinite) touched.push_back(v);
      dist[v] = d;
      entries.emplace_back(d, v);
    }
    edge_dijkstra(
        graph, dist, entries, [&](std::uint32_t u, double d) { return allowed(u) && !(d > limit); },
        [&](std::uint32_t, std::uint32_t u) {
          if (dist[u] == infinite) touched.push_back(u);
        },
        [&](std::uint32_t v, double) { settled.push_back(v); });
  }
};

double squared_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return x * x + y * y + z * z;
}

/// Total Gaussian curvature of a round protrusion end (a disc-like cap whose
/// rim runs straight along a tube: 2 pi by Gauss-Bonnet), less a margin for
/// the rim's own turning on a coarse mesh.
constexpr double cap_curvature = 0.85 * 2.0 * std::numbers::pi;
/// How far the cap ball may grow, in multiples of the protrusion's depth
/// (its far end's distance from its rim). One depth stops short on thick
/// limbs whose oblique rim makes the protrusion shallow (docs/method.md
/// gives the tip counts at 1, 1.5, 2 and 3).
constexpr double cap_depth_factor = 1.5;

/// The centre of the protrusion end around `far_end`: a geodesic ball grows
/// from it, over the whole mesh, until it holds `cap_curvature` of positive
/// angle deficit; the vertex of the ball nearest in space to the
/// curvature-weighted centroid of the ball is the end. On a hemispherical
/// cap that centroid lies on the axis, so the nearest vertex is the pole,
/// wherever on the cap `far_end` was. A ball that reaches `limit` (mesh
/// units) first (a cone-like end, flat surroundings) leaves `far_end` as it is.
std::uint32_t cap_centre(const MeshGraph& graph, std::uint32_t far_end, double limit, LocalDistances& ball,
                         std::span<const double> deficit) {
  const std::pair<std::uint32_t, double> seed{far_end, 0.0};
  ball.run(graph, std::span(&seed, 1), limit, [](std::uint32_t) { return true; });
  std::array<double, 3> centre{0, 0, 0};
  double held = 0.0;
  std::size_t used = 0;
  while (used < ball.settled.size() && held < cap_curvature) {
    const std::uint32_t v = ball.settled[used++];
    const double k = std::max(0.0, deficit[v]);
    for (int c = 0; c < 3; ++c) centre[c] += k * graph.positions[v][c];
    held += k;
  }
  if (held < cap_curvature) return far_end;
  for (double& c : centre) c /= held;
  std::uint32_t nearest = far_end;
  double best = infinite;
  for (std::size_t i = 0; i < used; ++i) {
    const std::uint32_t v = ball.settled[i];
    const double d2 = squared_distance(graph.positions[v], centre);
    if (d2 < best) best = d2, nearest = v;
  }
  return nearest;
}

/// The end of `birth`'s protrusion. The region is the component of
/// {rank > rank[level]} holding `birth`: the protrusion as it was just before
/// its first significant join at the saddle `level`; its rim is the
/// waterfront then. The region's vertex farthest from the rim is still
/// biased towards the side facing away from the source, because the rim is
/// a level set of the distance from the source and runs obliquely across a
/// thick limb; cap_centre() then centres it on the end, looking no farther
/// than cap_depth_factor times the protrusion's depth.
std::uint32_t apex_of_leaf(const MeshGraph& graph, std::span<const double> f, std::uint32_t birth,
                           std::uint32_t level, std::vector<std::uint32_t>& stamp, std::uint32_t mark,
                           LocalDistances& local, std::span<const double> deficit) {
  // Above the join in the sweep's strict order (f, then vertex index).
  const auto above = [&](std::uint32_t u) { return f[u] > f[level] || (f[u] == f[level] && u > level); };
  std::vector<std::uint32_t> region{birth};
  stamp[birth] = mark;
  for (std::size_t k = 0; k < region.size(); ++k) {
    for (std::uint32_t u : graph.ring(region[k])) {
      if (stamp[u] != mark && above(u)) {
        stamp[u] = mark;
        region.push_back(u);
      }
    }
  }
  std::vector<std::pair<std::uint32_t, double>> seeds;
  for (std::uint32_t v : region) {
    const auto ring = graph.ring(v);
    const auto lengths = graph.ring_lengths(v);
    double d = infinite;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      if (!above(ring[k])) d = std::min(d, lengths[k]);
    }
    if (d < infinite) seeds.emplace_back(v, d);
  }
  if (seeds.empty()) return birth;
  local.run(graph, seeds, infinite, [&](std::uint32_t u) { return stamp[u] == mark; });
  const std::uint32_t far_end = local.settled.back();
  return cap_centre(graph, far_end, cap_depth_factor * local.dist[far_end], local, deficit);
}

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
  // Per tip vertex: the saddle of the first significant join its protrusion
  // took part in (as elder or younger); no_join while there was none.
  std::vector<std::uint32_t> first_join(n, no_join);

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
        if (first_join[birth[r]] == no_join) first_join[birth[r]] = v;
        if (first_join[birth[elder]] == no_join) first_join[birth[elder]] = v;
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
  maxima.push_back({PointKind::maximum, top, infinite, infinite, false});
  for (CriticalPoint& m : maxima) m.join = first_join[m.vertex];
  if (source != top) points.push_back({PointKind::maximum, source, infinite, infinite, false});
  points.insert(points.end(), maxima.begin(), maxima.end());
  std::sort(points.begin(), points.end(), [](const CriticalPoint& a, const CriticalPoint& b) { return a.vertex < b.vertex; });
  return points;
}

std::vector<CriticalPoint> apex_placed(const MeshGraph& graph, std::span<const double> f, std::uint32_t source,
                                       std::vector<CriticalPoint> points, std::span<const double> deficits) {
  const std::size_t n = graph.vertex_count();
  assert(f.size() == n && source < n && deficits.size() == n);
  std::vector<std::uint32_t> stamp(n, 0);
  LocalDistances local;
  std::uint32_t mark = 0;
  // The source's protrusion, seen from the other side: f is the distance
  // from it, so the source is already the farthest vertex from the
  // waterfront at the lowest saddle; only the centring is left.
  double lowest = infinite;
  for (const CriticalPoint& p : points)
    if (p.kind == PointKind::saddle) lowest = std::min(lowest, f[p.vertex]);
  // Moves are decided on the sweep's vertices, in the order the sweep gave.
  std::optional<std::uint32_t> top;
  for (const CriticalPoint& p : points)
    if (p.kind == PointKind::maximum && (!top || f[p.vertex] > f[*top] || (f[p.vertex] == f[*top] && p.vertex > *top)))
      top = p.vertex;
  std::vector<CriticalPoint> moved;
  moved.reserve(points.size());
  std::optional<CriticalPoint> source_point;
  for (CriticalPoint p : points) {
    if (p.kind == PointKind::maximum && p.vertex == source && p.vertex != top) {
      if (lowest < infinite) p.vertex = cap_centre(graph, source, lowest, local, deficits);
      source_point = p;
      continue;
    }
    if (p.kind == PointKind::maximum && p.join != no_join)
      p.vertex = apex_of_leaf(graph, f, p.vertex, p.join, stamp, ++mark, local, deficits);
    moved.push_back(p);
  }
  // A source centred onto the sweep's global maximum is that maximum.
  if (source_point && source_point->vertex != top) moved.push_back(*source_point);
  std::sort(moved.begin(), moved.end(), [](const CriticalPoint& a, const CriticalPoint& b) { return a.vertex < b.vertex; });
  return moved;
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
