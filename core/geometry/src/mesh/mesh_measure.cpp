#include "mesh_measure.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace topomatch::detail {
namespace {

std::uint32_t boundary_loop_count(const Mesh& mesh) {
  // Sized by num_halfedges(), which counts removed ones too: indices run that far.
  std::vector<bool> seen(mesh.num_halfedges(), false);
  std::uint32_t loops = 0;
  for (const auto h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[h.idx()]) continue;
    ++loops;
    auto g = h;
    do {
      seen[g.idx()] = true;
      g = mesh.next(g);
    } while (g != h && !seen[g.idx()]);
  }
  return loops;
}

}  // namespace

void measure(const Mesh& mesh, MeshReport& report) {
  report.vertices = mesh.number_of_vertices();
  report.faces = mesh.number_of_faces();
  report.edges = mesh.number_of_edges();
  report.boundary_loops = boundary_loop_count(mesh);
  const auto euler = static_cast<std::int64_t>(report.vertices) - static_cast<std::int64_t>(report.edges) +
                     static_cast<std::int64_t>(report.faces);
  report.genus = (2 - static_cast<std::int64_t>(report.boundary_loops) - euler) / 2;
  report.bbox_min = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  report.bbox_max = {-report.bbox_min[0], -report.bbox_min[1], -report.bbox_min[2]};
  for (const auto v : mesh.vertices()) {
    const Point3& p = mesh.point(v);
    for (int axis = 0; axis < 3; ++axis) {
      const auto a = static_cast<std::size_t>(axis);
      report.bbox_min[a] = std::min(report.bbox_min[a], p[axis]);
      report.bbox_max[a] = std::max(report.bbox_max[a], p[axis]);
    }
  }
  report.area = CGAL::Polygon_mesh_processing::area(mesh);
}

}  // namespace topomatch::detail
