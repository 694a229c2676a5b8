// The sum of geodesic distance G(v) and its normalization G_norm (section 3.2.1).
#pragma once

#include "topomatch/geodesic/distance_solver.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// G(v) = sum over vertices p of g(v, p) * area(p), the discrete form of the
/// surface integral, from the distances `dist` of one source v and the vertex
/// areas (same size). Unreachable vertices are skipped.
double geodesic_sum(std::span<const double> dist, std::span<const double> areas);

/// The range of G used for G_norm, and how it was found.
struct GSumRange {
  double g_min = 0.0, g_max = 0.0;
  std::uint32_t argmin = 0, argmax = 0;  ///< vertices where they were found
  int evaluations = 0;                   ///< geodesic sums computed by the search itself
};

/// Exact: G at every vertex (vertex_count() solver runs spread over `threads`
/// threads, at least 1). For checking and small meshes.
GSumRange exact_gsum_range(const MeshGraph& graph, const DistanceSolver& solver, unsigned threads);

/// A vertex whose G is already known (topological points, diameter ends).
struct KnownGSum {
  std::uint32_t vertex = 0;
  double g = 0.0;
};

/// The paper's approximation: min G by a golden-section search on the index
/// of the diameter `path`, assuming G is unimodal along it, at most
/// `max_evaluations` new sums (the paper: under 20). Max G (and a possible
/// smaller min) from `known`, which should hold both path ends: G is largest
/// at protrusion tips, and those are topological points. Precondition: path
/// non-empty.
GSumRange approximate_gsum_range(const MeshGraph& graph, const DistanceSolver& solver, std::span<const std::uint32_t> path,
                                 std::span<const KnownGSum> known, int max_evaluations = 19);

/// (g - g_min) / (g_max - g_min) clamped to [0, 1]; 0 when the range is empty.
double g_norm(double g, const GSumRange& range) noexcept;

}  // namespace topomatch
