// Internal: the triangles of one polygon of a soup, for read_mesh.cpp. Free of
// CGAL (plain doubles) so that it builds fast and reads like the algorithm.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomatch::detail {

/// What a polygon turned out to be once projected on its best-fit plane.
enum class PolygonShape {
  convex,             ///< every corner turns the same way, once around
  non_convex,         ///< simple, with reflex corners: ear-clipped
  self_intersecting,  ///< ear clipping found no ear at some step: triangulated anyway, triangles may overlap
  degenerate,         ///< no area (collinear corners, a polygon that folds back on itself): no triangles
  too_complex,        ///< non-convex with corners^2 over the work limit: no triangles
};

struct PolygonTriangles {
  PolygonShape shape = PolygonShape::degenerate;
  /// Corner numbers (0..n-1 into the input), n - 2 triangles wound like the
  /// polygon, so that their normals agree with its Newell normal; empty when
  /// the shape is degenerate or too_complex.
  std::vector<std::array<std::size_t, 3>> triangles;
  std::uint64_t work = 0;  ///< corners^2 when ear clipping ran, else 0
};

/// Triangulates one polygon given its corner positions in order (n >= 3,
/// consecutive corners distinct, all finite). The polygon is projected on the
/// plane through its centroid normal to its Newell normal. A triangle is
/// returned as is; a quad is split along its shorter diagonal unless that
/// diagonal leaves the quad (a dart), then along the other; a convex polygon
/// becomes a zigzag strip (no corner in more than 4 triangles); any other is ear-clipped in O(n^2) time, which
/// is refused (too_complex) when n * n > max_work. Degenerate when twice the
/// area is below 1e-12 of the polygon's squared extent (the threshold
/// read_mesh uses for triangles). Never throws except std::bad_alloc.
PolygonTriangles polygon_triangles(std::span<const std::array<double, 3>> corners, std::uint64_t max_work);

}  // namespace topomatch::detail
