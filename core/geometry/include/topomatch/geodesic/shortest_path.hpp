// A shortest path read back from a distance field.
#pragma once

#include "topomatch/geodesic/mesh_graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// Vertices of a shortest path from the field's source to `target`, source
/// first, found by walking from `target` to the neighbour u minimizing
/// dist[u] + |u target| among those strictly closer to the source. `dist` are
/// the distances from the source (dist[source] == 0). Empty when `target` is unreachable.
std::vector<std::uint32_t> shortest_path(const MeshGraph& graph, std::span<const double> dist, std::uint32_t target);

}  // namespace topomatch
