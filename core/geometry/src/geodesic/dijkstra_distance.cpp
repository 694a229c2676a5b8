// Dijkstra over the CSR edge graph: the geodesic distance g(p, q) of
// sections 3.1 (LSD sweep from the diameter end) and 3.2 (G, c(t), bands).
#include "topomatch/geodesic/dijkstra_distance.hpp"

#include <cassert>

namespace topomatch {

void DijkstraDistance::distances(std::uint32_t source, std::span<double> out) const {
  assert(out.size() == graph_->vertex_count());
  assert(source < graph_->vertex_count());
  std::fill(out.begin(), out.end(), unreachable);
  out[source] = 0.0;
  const DijkstraEntry seed{0.0, source};
  edge_dijkstra(*graph_, out, std::span(&seed, 1), admit_all, ignore_reached, ignore_settled,
                graph_->vertex_count() / 4 + 16);
}

}  // namespace topomatch
