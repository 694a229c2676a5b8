// The two (approximately) farthest vertices and the geodesic path between them:
// the LSD's preparation stage (section 3.1) and the search line for min G (3.2.1).
#pragma once

#include "topomatch/geodesic_distance.hpp"

#include <cstdint>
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

/// Double sweep: the vertex farthest from `start` becomes `source`, the vertex
/// farthest from it becomes `target` (ties to the smaller index). Three runs
/// of `solver`. Precondition: start < vertex_count(), at least one other
/// reachable vertex for a non-zero length.
Diameter diameter(const MeshGraph& graph, const DistanceSolver& solver, std::uint32_t start = 0);

}  // namespace topomatch
