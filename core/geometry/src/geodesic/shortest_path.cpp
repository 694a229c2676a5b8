#include "topomatch/geodesic/shortest_path.hpp"

#include "topomatch/geodesic/distance_solver.hpp"

#include <algorithm>

namespace topomatch {

std::vector<std::uint32_t> shortest_path(const MeshGraph& graph, std::span<const double> dist, std::uint32_t target) {
  std::vector<std::uint32_t> path;
  if (target >= dist.size() || !(dist[target] < unreachable)) return path;
  std::uint32_t cur = target;
  path.push_back(cur);
  while (dist[cur] > 0.0) {
    const auto ring = graph.ring(cur);
    const auto lens = graph.ring_lengths(cur);
    std::uint32_t best = cur;
    double best_value = unreachable;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t u = ring[k];
      if (!(dist[u] < dist[cur])) continue;
      const double value = dist[u] + lens[k];
      if (value < best_value) {
        best_value = value;
        best = u;
      }
    }
    if (best == cur) break;  // a local minimum other than the source: not a Dijkstra field
    cur = best;
    path.push_back(cur);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace topomatch
