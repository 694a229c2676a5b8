// The two (approximately) farthest vertices and the geodesic path between them:
// the LSD's preparation stage (section 3.1) and the search line for min G (3.2.1).
#pragma once

#include "topomatch/geodesic/distance_solver.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace topomatch {

struct Diameter {
  std::uint32_t source = 0;                  ///< one end; the sweep starts here
  std::uint32_t target = 0;                  ///< the vertex farthest from `source`
  double length = 0.0;                       ///< g(source, target), mesh units
  std::vector<std::uint32_t> path;           ///< source ... target, consecutive vertices adjacent
  std::vector<double> source_distances;      ///< g(source, v) for every v
  std::vector<double> target_distances;      ///< g(target, v) for every v
};

/// Repeated sweep: from `start` (default: the vertex farthest from the
/// area-weighted centroid, usually a protrusion tip) to its farthest vertex,
/// the `source`; then to the vertex farthest from the source, the `target`;
/// while the vertex farthest from the target is farther still, the target
/// becomes the source (at most 4 extra rounds). Ties go to the smaller index.
/// Three or more solver runs. Precondition: start < vertex_count().
Diameter diameter(const MeshGraph& graph, const DistanceSolver& solver, std::optional<std::uint32_t> start = std::nullopt);

}  // namespace topomatch
