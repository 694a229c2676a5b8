// Alone in its file because CGAL's edge-collapse templates are the heaviest in core.
#include "topomatch/mesh/decimated.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/boost/graph/helpers.h>

#include <cassert>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <utility>

namespace topomatch {

Expected<Mesh> decimated(const Mesh& mesh, double keep_fraction) {
  assert(keep_fraction > 0.0 && keep_fraction <= 1.0);
  if (!(keep_fraction > 0.0 && keep_fraction <= 1.0))
    return make_error(ErrorCode::descriptor_failed, "decimation keep fraction " + std::to_string(keep_fraction) +
                                                        " is outside (0, 1]");
  if (!CGAL::is_triangle_mesh(mesh))
    return make_error(ErrorCode::descriptor_failed, "decimation needs a triangle mesh");
  // The copy allocates as much as the mesh itself: inside the try, so that a
  // bad_alloc on a huge mesh becomes an Error here rather than escaping core.
  std::optional<Mesh> copied;
  try {
    copied.emplace(mesh);
    if (keep_fraction == 1.0) return std::move(*copied);
    Mesh& out = *copied;
    // Each collapse of an interior edge removes one vertex and three edges, so
    // the edge count at which to stop follows from the vertex target. At
    // least 4 vertices stay (a tetrahedron); a mesh with no more than that has
    // nothing to remove, and one with fewer is refused by the check below.
    const auto vertices = static_cast<std::size_t>(out.number_of_vertices());
    const auto target = static_cast<std::size_t>(std::llround(keep_fraction * static_cast<double>(vertices)));
    const std::size_t kept = std::max<std::size_t>(target, 4);
    const std::size_t removed = vertices > kept ? vertices - kept : 0;
    if (removed > 0) {
      const std::size_t edges = out.number_of_edges();
      const std::size_t edge_target = edges > 3 * removed ? edges - 3 * removed : 6;
      CGAL::Surface_mesh_simplification::Count_stop_predicate<Mesh> stop(edge_target + 1);
      CGAL::Surface_mesh_simplification::edge_collapse(out, stop);
      out.collect_garbage();
    }
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("decimation failed: ") + e.what());
  }
  const Mesh& out = *copied;
  if (!CGAL::is_valid_polygon_mesh(out) || out.number_of_faces() < 4 ||
      (CGAL::is_closed(mesh) && !CGAL::is_closed(out)))
    return make_error(ErrorCode::descriptor_failed, "decimation did not give a valid mesh");
  return std::move(*copied);
}

}  // namespace topomatch
