// Gaussian curvature by angle deficit and the curvature distribution V(t) of
// a topological point (section 3.2.2).
#pragma once

#include "topomatch/geodesic/mesh_graph.hpp"

#include <span>
#include <vector>

namespace topomatch {

/// Angle deficit K_G per vertex: 2 pi minus the sum of its corner angles
/// (pi minus the sum at boundary vertices), radians; 0 for isolated vertices.
std::vector<double> angle_deficits(const MeshGraph& graph);

/// 1 - 1 / (1 + |K_G|) per vertex, in [0, 1): the paper's normalization that
/// keeps spikes at corners and noise from dominating.
std::vector<double> normalized_curvature(std::span<const double> angle_deficits);

/// V(t): `bands` (>= 1) sums of `curvature` over the vertices q whose distance
/// `dist[q]` from t falls in band i = floor(bands * dist / c(t)), c(t) = the
/// largest finite distance (the farthest vertex goes into the last band).
/// The vector is then divided by its sum so that it sums to 1 (all zeros when
/// the surface is flat): the raw sums grow with the vertex count, their shares
/// do not (docs/method.md). Unreachable vertices are skipped.
std::vector<double> curvature_distribution(std::span<const double> dist, std::span<const double> curvature, int bands);

}  // namespace topomatch
