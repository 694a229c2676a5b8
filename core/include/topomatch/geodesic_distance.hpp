// Single-source geodesic distances on a mesh graph, behind one small interface
// so that a smoother solver (e.g. the heat method) can replace Dijkstra.
#pragma once

#include "topomatch/error.hpp"
#include "topomatch/mesh.hpp"
#include "topomatch/mesh_graph.hpp"

#include <cstdint>
#include <limits>
#include <memory>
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

/// Tunables of the heat-method solver.
struct HeatOptions {
  /// Build the cotan Laplacian on CGAL's intrinsic Delaunay triangulation of
  /// the mesh (edge flips, same vertices) instead of on the mesh itself. It
  /// costs ~1.3x the construction time, and on remeshed scans, whose obtuse
  /// triangles spoil the direct cotan Laplacian, it is what makes the heat
  /// method worth having (mean error against exact geodesics 1.7% instead
  /// of 6.1%; Dijkstra: 5.1%). It also "mollifies" zero-area faces instead
  /// of producing NaN.
  bool intrinsic_delaunay = true;
  /// Independent solver copies, so that up to this many threads query at
  /// once; further callers wait, and 1 serializes all queries. Each copy has
  /// its own factorization: this many times the memory and build CPU (the
  /// copies are built on as many threads).
  unsigned instances = 1;
};

/// Geodesic distances by the heat method (Crane, Weischedel & Wardetzky
/// 2013) through CGAL's Heat_method_3: heat diffused from the source for a
/// time of (mean edge length)^2, its normalized gradient integrated back by a
/// Poisson solve. Both sparse systems are factorized once, at construction;
/// a query is two back-substitutions and two sweeps over the faces. Smooth
/// and close to the true surface geodesic (not the edge-graph zig-zag), but
/// approximate near the source and not exactly symmetric.
///
/// Guarantees: `out[source] == 0`; every value finite and >= 0 on the
/// source's connected component (CGAL takes |phi - phi(source)|, and the
/// solver clamps what is left to [0, inf), mapping anything non-finite to
/// `unreachable` rather than returning NaN); `unreachable` on other components
/// and on isolated vertices. Vertex indices are the Surface_mesh indices, as
/// in mesh_graph(). Safe to call from several threads: CGAL's object keeps
/// per-query state, so each query locks one of `instances` copies. A CGAL
/// failure inside a query (never seen once construction succeeded) escapes
/// as CGAL::Failure_exception, a std::exception, which describe() catches.
/// Owns a copy of the mesh: the argument need not outlive it.
class HeatDistance final : public DistanceSolver {
public:
  HeatDistance(HeatDistance&&) noexcept;
  HeatDistance& operator=(HeatDistance&&) noexcept;
  ~HeatDistance() override;

  using DistanceSolver::distances;
  void distances(std::uint32_t source, std::span<double> out) const override;
  std::size_t vertex_count() const noexcept override;

  struct State;  ///< defined in heat_distance.cpp (keeps Eigen out of this header)

private:
  explicit HeatDistance(std::unique_ptr<State> state) noexcept;
  friend Expected<HeatDistance> heat_distance(const Mesh& mesh, const HeatOptions& options);
  std::unique_ptr<State> state_;
};

/// Builds and factorizes the heat-method solver of `mesh` (a triangle mesh as
/// from read_mesh or generate_shape; removed elements must have been
/// collected). Costs ~30 ms at 5k vertices and ~0.6 s at 50k (one core);
/// a query then ~2 ms and ~50 ms, 4-8x one Dijkstra run (docs/method.md,
/// "Heat method versus Dijkstra"). Errors: descriptor_failed when the mesh has no
/// face, when a face is degenerate and `intrinsic_delaunay` is off, or when
/// CGAL/Eigen fail (factorization failure, a NaN field, out of memory);
/// bad_parameter when `instances` is 0; internal_error for any other
/// exception. Never throws.
Expected<HeatDistance> heat_distance(const Mesh& mesh, const HeatOptions& options = {});

/// Vertices of a shortest path from the solver's source to `target`, source
/// first, found by walking from `target` to the neighbour u minimizing
/// dist[u] + |u target| among those strictly closer to the source. `dist` are
/// the distances from the source (dist[source] == 0). Empty when `target` is unreachable.
std::vector<std::uint32_t> shortest_path(const MeshGraph& graph, std::span<const double> dist, std::uint32_t target);

}  // namespace topomatch
