// Shortest paths along mesh edges: the geodesic distance g(p, q) of sections
// 3.1 (the sweep from the diameter's end) and 3.2 (G, c(t), the bands).
#pragma once

#include "topomatch/geodesic/distance_solver.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace topomatch {

/// A vertex waiting in edge_dijkstra's heap: (distance, vertex), ordered by
/// distance and then by index, so that the order of settling is the same on
/// every run.
using DijkstraEntry = std::pair<double, std::uint32_t>;

/// The one multi-source Dijkstra along mesh edges (binary heap, lazy
/// deletion) that every edge-graph distance in core runs: single-source
/// fields, the nearest of several sources, balls and bounded local searches.
/// `dist` holds each vertex's distance so far (`unreachable` where none) and
/// `seeds` the entries to start from, whose distances the caller has set.
/// Each vertex is settled once, in increasing (distance, index): settle(v, d).
/// An edge v -> u of length l is taken when d + l < dist[u] and
/// admit(u, d + l); then reached(v, u) is called, before dist[u] is lowered.
/// `heap_reserve` is how many entries to make room for at once.
template <class Admit, class Reached, class Settle>
void edge_dijkstra(const MeshGraph& g, std::span<double> dist, std::span<const DijkstraEntry> seeds, Admit&& admit,
                   Reached&& reached, Settle&& settle, std::size_t heap_reserve = 16) {
  std::vector<DijkstraEntry> heap;
  heap.reserve(std::max(heap_reserve, seeds.size()));
  heap.assign(seeds.begin(), seeds.end());
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  const std::uint32_t* nb = g.neighbors.data();
  const double* len = g.lengths.data();
  const std::uint32_t* off = g.offsets.data();
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, v] = heap.back();
    heap.pop_back();
    if (d > dist[v]) continue;  // stale entry (lazy deletion)
    settle(v, d);
    for (std::uint32_t k = off[v], end = off[v + 1]; k < end; ++k) {
      const double nd = d + len[k];
      const std::uint32_t u = nb[k];
      if (nd < dist[u] && admit(u, nd)) {
        reached(v, u);
        dist[u] = nd;
        heap.emplace_back(nd, u);
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    }
  }
}

/// For edge_dijkstra's callbacks that have nothing to do.
inline constexpr auto admit_all = [](std::uint32_t, double) { return true; };
inline constexpr auto ignore_reached = [](std::uint32_t, std::uint32_t) {};
inline constexpr auto ignore_settled = [](std::uint32_t, double) {};

/// Exact shortest paths along mesh edges (Dijkstra, binary heap with lazy
/// deletion). Edge-graph distances overestimate surface geodesics by a few
/// percent on irregular meshes; every stage of the descriptor is normalized, so
/// this bias mostly cancels. Keeps a reference to `graph`: it must outlive the solver.
class DijkstraDistance final : public DistanceSolver {
public:
  explicit DijkstraDistance(const MeshGraph& graph) noexcept : graph_(&graph) {}
  using DistanceSolver::distances;
  void distances(std::uint32_t source, std::span<double> out) const override;
  std::size_t vertex_count() const noexcept override { return graph_->vertex_count(); }

private:
  const MeshGraph* graph_;
};

}  // namespace topomatch
