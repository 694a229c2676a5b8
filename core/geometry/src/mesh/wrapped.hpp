// Internal: the watertight surface of a model that is not one closed
// manifold (several parts, non-manifold edges), made by CGAL's 3D Alpha
// Wrapping of all its triangles (docs/mesh-input.md, "Models of several
// parts").
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {
class CpuBudget;
}

namespace topomatch::detail {

/// alpha = the soup's bounding-box diagonal / wrap_alpha_divisor, offset =
/// alpha * wrap_offset_fraction (docs/mesh-input.md says where they were
/// chosen).
inline constexpr double wrap_alpha_divisor = 40.0;
inline constexpr double wrap_offset_fraction = 0.25;

struct Wrapped {
  Mesh mesh;  ///< one closed shell
  double alpha = 0.0;
  double offset = 0.0;
  std::uint32_t shells = 1;   ///< shells the wrap had: parts further apart than alpha stay apart
  double dropped_area = 0.0;  ///< the area of the shells other than the largest, left out
};

/// The alpha wrap of the triangles (indices into `points`): closed,
/// 2-manifold, outward oriented. Bounded: budget_exceeded once `budget` is
/// used up (checked as the wrap grows), mesh_too_large past `max_vertices`
/// wrap vertices.
Expected<Wrapped> wrapped_triangles(const std::vector<Point3>& points,
                                    const std::vector<std::vector<std::size_t>>& triangles, const CpuBudget* budget,
                                    std::size_t max_vertices);

}  // namespace topomatch::detail
