// Shortest paths along mesh edges: the geodesic distance g(p, q) of sections
// 3.1 (the sweep from the diameter's end) and 3.2 (G, c(t), the bands).
#pragma once

#include "topomatch/geodesic/distance_solver.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"

namespace topomatch {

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
