// Plain types of the shape generator: what to generate and what is known about
// the result by construction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace topomatch {

enum class ShapeKind { sphere, ellipsoid, torus, double_torus, creature };

/// "sphere", "ellipsoid", "torus", "double_torus", "creature".
std::string_view to_string(ShapeKind kind) noexcept;
std::optional<ShapeKind> shape_kind_from_name(std::string_view name) noexcept;

struct ShapeOptions {
  ShapeKind kind = ShapeKind::creature;
  int limbs = 4;                        ///< creature only: 1..8
  int species = 0;                      ///< creature only: limb lengths/thickness family, 0..5 (docs/shapes.md)
  int pose = 0;                         ///< creature only: joint angles, any int (deterministic per value)
  std::size_t target_vertices = 5000;   ///< the mesh has this many vertices within 10%
  std::uint64_t seed = 0;               ///< creature only: extra variation; equal options give equal meshes
};

/// A feature point known by construction: a position on (or within a small
/// distance of) the surface, the mesh vertex nearest to it, and for limb
/// features which limb (0-based; -1 for the body) and that limb's length.
struct FeaturePoint {
  std::array<double, 3> position{};
  std::uint32_t vertex = 0;
  int limb = -1;
  double limb_length = 0.0;
  /// Junctions only: the fillet where the smooth union blends the limb into
  /// the body, as mesh vertices within three limb radii of the attachment
  /// point where the blend is active (body and limb fields closer than the
  /// blend radius) or that sit on an edge crossing the seam (the two fields
  /// equal). The junction is this band around the limb's base, not one
  /// point of it: an LSD saddle sits wherever on it the waterfront closes
  /// around the limb (docs/shapes.md).
  std::vector<std::uint32_t> fillet;
};

struct ShapeTruth {
  std::vector<FeaturePoint> tips;       ///< protrusion tips: limb ends; for plain shapes the extremes
  std::vector<FeaturePoint> junctions;  ///< where each limb meets the body
  int genus = 0;
  std::uint64_t vertices = 0;           ///< of the generated mesh (within 10% of target_vertices)
  std::uint64_t faces = 0;              ///< triangles of the generated mesh
};

}  // namespace topomatch
