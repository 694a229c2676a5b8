// Section 3.1 (LSD preparation after Lazarus & Verroust): the source of the
// waterfront sweep is an end of the mesh's geodesic diameter, found by a double
// sweep; the path is also where section 3.2.1 searches for min G.
#include "topomatch/diameter.hpp"

#include <cassert>

namespace topomatch {
namespace {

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

}  // namespace

Diameter diameter(const MeshGraph& graph, const DistanceSolver& solver, std::uint32_t start) {
  assert(start < graph.vertex_count());
  Diameter dia;
  dia.source = farthest(solver.distances(start));
  dia.source_distances = solver.distances(dia.source);
  dia.target = farthest(dia.source_distances);
  dia.length = dia.source_distances[dia.target];
  // The target's own field is needed anyway (it is a topological point) and
  // gives a symmetric path check for free.
  dia.target_distances = solver.distances(dia.target);
  dia.path = shortest_path(graph, dia.source_distances, dia.target);
  return dia;
}

}  // namespace topomatch
