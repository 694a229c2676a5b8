// Dijkstra over the CSR edge graph: the geodesic distance g(p, q) of
// sections 3.1 (LSD sweep from the diameter end) and 3.2 (G, c(t), bands).
#include "topomatch/geodesic/dijkstra_distance.hpp"

#include <cassert>
#include <queue>
#include <utility>

namespace topomatch {

void DijkstraDistance::distances(std::uint32_t source, std::span<double> out) const {
  const MeshGraph& g = *graph_;
  assert(out.size() == g.vertex_count());
  assert(source < g.vertex_count());
  std::fill(out.begin(), out.end(), unreachable);
  using Entry = std::pair<double, std::uint32_t>;
  std::vector<Entry> storage;
  storage.reserve(g.vertex_count() / 4 + 16);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap(std::greater<>{}, std::move(storage));
  out[source] = 0.0;
  heap.emplace(0.0, source);
  const std::uint32_t* nb = g.neighbors.data();
  const double* len = g.lengths.data();
  const std::uint32_t* off = g.offsets.data();
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > out[v]) continue;  // stale entry (lazy deletion)
    for (std::uint32_t k = off[v], end = off[v + 1]; k < end; ++k) {
      const double nd = d + len[k];
      const std::uint32_t u = nb[k];
      if (nd < out[u]) {
        out[u] = nd;
        heap.emplace(nd, u);
      }
    }
  }
}

}  // namespace topomatch
