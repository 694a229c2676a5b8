// Single-source geodesic distances on a mesh graph, behind one small interface
// so that a smoother solver (e.g. the heat method) can replace Dijkstra.
#pragma once

#include "topomatch/mesh_graph.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace topomatch {

/// Distance of a vertex that no path reaches.
inline constexpr double unreachable = std::numeric_limits<double>::infinity();

/// Computes distances from one source vertex to every vertex. Implementations
/// are safe to call from several threads at once.
class DistanceSolver {
public:
  virtual ~DistanceSolver() = default;
  /// Writes into `out` (vertex_count() entries) the distance from `source` to
  /// each vertex, in mesh units; `unreachable` when no path exists; never NaN.
  virtual void distances(std::uint32_t source, std::span<double> out) const = 0;
  virtual std::size_t vertex_count() const noexcept = 0;

  /// Convenience overload returning a fresh vector.
  std::vector<double> distances(std::uint32_t source) const {
    std::vector<double> d(vertex_count());
    distances(source, d);
    return d;
  }
};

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

/// Vertices of a shortest path from the solver's source to `target`, source
/// first, found by walking from `target` to the neighbour u minimizing
/// dist[u] + |u target| among those strictly closer to the source. `dist` are
/// the distances from the source (dist[source] == 0). Empty when `target` is unreachable.
std::vector<std::uint32_t> shortest_path(const MeshGraph& graph, std::span<const double> dist, std::uint32_t target);

}  // namespace topomatch
