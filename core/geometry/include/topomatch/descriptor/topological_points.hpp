// Topological points from the waterfront (Level Set Diagram) sweep of section
// 3.1: local maximum points (maxima and the minimum) and saddles, with the
// paper's depth-first check realised as branch significance (docs/method.md).
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/geodesic/mesh_graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// CriticalPoint::join of a maximum that never joined.
inline constexpr std::uint32_t no_join = 0xffffffffu;

struct CriticalPoint {
  PointKind kind = PointKind::maximum;
  std::uint32_t vertex = 0;
  /// For a maximum: f(maximum) - f(saddle where its branch joins an older
  /// one); for a saddle: the largest such length among the branches it joins.
  /// Infinite for the source, the global maximum and handle saddles.
  double branch_length = 0.0;
  /// Surface area of that branch (mesh units squared); infinite as above.
  double branch_area = 0.0;
  /// A saddle that closes a loop of the waterfront (a handle, genus) rather
  /// than joining two protrusions.
  bool handle = false;
  /// For a local maximum point: the saddle vertex where its protrusion first
  /// took part in a significant join; no_join when it never did (the source,
  /// a shape without saddles).
  std::uint32_t join = no_join;
};

/// Thresholds of the depth-first check, in mesh units (describe() derives
/// them from the diameter and the surface area).
struct BranchThresholds {
  double min_length = 0.0;  ///< a protrusion must reach this far beyond its saddle
  double min_area = 0.0;    ///< and hold this much surface beyond it
};

/// The paper's extraction (section 3.1 with the depth-first check). `f` is
/// the geodesic distance from `source` (the sweep's minimum, f[source] == 0).
/// Ties in f are broken by vertex index. The sweep is run from the top down
/// with a union-find over the already-swept ("beyond the front") vertices:
/// each saddle joins protrusions, the younger of which (lower maximum) ends
/// there; it is registered with that maximum only when the protrusion passes
/// both thresholds (case A); otherwise the protrusion and its maximum are
/// folded into the older one (cases B and C). Handle saddles (a waterfront
/// closing on itself: 2 * genus of them on a closed surface) are always kept.
/// Each local maximum point sits where its waterfront closed (the paper's
/// rule; on a thick limb that is the rim of its end cap facing away from the
/// source) and carries its first significant join in `join`. Points come out
/// sorted by vertex index; the source and the global maximum are always present.
std::vector<CriticalPoint> topological_points(const MeshGraph& graph, std::span<const double> f, std::uint32_t source,
                                              const BranchThresholds& thresholds);

/// `points` (topological_points of the same graph, f and source) with every
/// local maximum point moved to the end of its protrusion: the vertex of the
/// protrusion, as it was just before its first significant join, farthest
/// (along edges) from its rim, then centred on the curvature of the end cap
/// (docs/method.md). The source is centred the same way; saddles do not move.
/// `deficits` are the angle deficits of curvature_distribution.hpp, one per
/// vertex. Costs one edge-graph distance run restricted to each protrusion.
/// Sorted by vertex index.
std::vector<CriticalPoint> apex_placed(const MeshGraph& graph, std::span<const double> f, std::uint32_t source,
                                       std::vector<CriticalPoint> points, std::span<const double> deficits);

/// Plain LSD without the check: every vertex whose one-ring has no lower
/// neighbour (minimum), no upper neighbour (maximum), or two or more upper or
/// lower arcs (saddle). Sorted by vertex index.
std::vector<CriticalPoint> plain_lsd_points(const MeshGraph& graph, std::span<const double> f);

}  // namespace topomatch
