// Section 3.1 (LSD preparation after Lazarus & Verroust): the source of the
// waterfront sweep is an end of the mesh's geodesic diameter, found by a double
// sweep; the path is also where section 3.2.1 searches for min G.
#include "topomatch/geodesic/diameter.hpp"

#include "topomatch/geodesic/shortest_path.hpp"

#include <array>
#include <cassert>
#include <utility>

namespace topomatch {
namespace {

constexpr int max_extra_sweeps = 4;

std::uint32_t farthest(std::span<const double> d) {
  std::uint32_t best = 0;
  double best_d = -1.0;
  for (std::uint32_t i = 0; i < d.size(); ++i) {
    if (d[i] < unreachable && d[i] > best_d) {
      best_d = d[i];
      best = i;
    }
  }
  return best;
}

std::uint32_t farthest_from_centroid(const MeshGraph& graph) {
  std::array<double, 3> c{0.0, 0.0, 0.0};
  double total = 0.0;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) c[k] += graph.areas[v] * graph.positions[v][k];
    total += graph.areas[v];
  }
  if (total > 0.0) {
    for (double& x : c) x /= total;
  }
  std::uint32_t best = 0;
  double best_d = -1.0;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    const auto& p = graph.positions[v];
    const double d = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]);
    if (d > best_d) best_d = d, best = v;
  }
  return best;
}

}  // namespace

Diameter diameter(const MeshGraph& graph, const DistanceSolver& solver, std::optional<std::uint32_t> start) {
  Diameter dia;
  const std::uint32_t s0 = start ? *start : farthest_from_centroid(graph);
  assert(s0 < graph.vertex_count());
  dia.source = farthest(solver.distances(s0));
  dia.source_distances = solver.distances(dia.source);
  dia.target = farthest(dia.source_distances);
  dia.length = dia.source_distances[dia.target];
  dia.target_distances = solver.distances(dia.target);
  // A plain double sweep can lock onto a short girth (the two sides of a fat
  // body) instead of the long axis; keep sweeping while the far end moves on.
  for (int round = 0; round < max_extra_sweeps; ++round) {
    const std::uint32_t next = farthest(dia.target_distances);
    const double len = dia.target_distances[next];
    if (!(len > dia.length * (1.0 + 1e-9))) break;
    dia.source = dia.target;
    dia.source_distances = std::move(dia.target_distances);
    dia.target = next;
    dia.length = len;
    dia.target_distances = solver.distances(next);
  }
  dia.path = shortest_path(graph, dia.source_distances, dia.target);
  return dia;
}

}  // namespace topomatch
