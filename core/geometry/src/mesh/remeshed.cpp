#include "topomatch/mesh/remeshed.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <utility>

namespace topomatch {

namespace {

/// Isotropic remeshing of a copy to edges of `target` length.
Expected<Mesh> remeshed_to(const Mesh& mesh, double target) {
  std::optional<Mesh> copied;
  try {
    copied.emplace(mesh);
    CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(*copied), target, *copied,
                                                       CGAL::parameters::number_of_iterations(3));
    copied->collect_garbage();
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("remeshing failed: ") + e.what());
  }
  if (!CGAL::is_valid_polygon_mesh(*copied) || copied->number_of_faces() < 4)
    return make_error(ErrorCode::descriptor_failed, "remeshing did not give a valid mesh");
  return std::move(*copied);
}

}  // namespace

Expected<Mesh> remeshed(const Mesh& mesh, double edge_factor) {
  if (!(edge_factor >= 0.25 && edge_factor <= 4.0))
    return make_error(ErrorCode::bad_parameter, "the remeshing edge factor must be in [0.25, 4]");
  if (!CGAL::is_triangle_mesh(mesh)) return make_error(ErrorCode::descriptor_failed, "remeshing needs a triangle mesh");
  if (mesh.number_of_edges() == 0) return make_error(ErrorCode::descriptor_failed, "remeshing needs edges");
  double total = 0.0;
  for (const auto e : mesh.edges())
    total += std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  return remeshed_to(mesh, edge_factor * total / static_cast<double>(mesh.number_of_edges()));
}

Expected<Mesh> refined(const Mesh& mesh, std::size_t target_vertices) {
  if (target_vertices < 4) return make_error(ErrorCode::bad_parameter, "refining needs a target of at least 4 vertices");
  if (!CGAL::is_triangle_mesh(mesh)) return make_error(ErrorCode::descriptor_failed, "refining needs a triangle mesh");
  const double area = CGAL::Polygon_mesh_processing::area(mesh);
  if (!(area > 0.0)) return make_error(ErrorCode::zero_area, "refining needs a surface of some area");
  return remeshed_to(mesh, std::sqrt(2.0 * area / (std::sqrt(3.0) * static_cast<double>(target_vertices))));
}

}  // namespace topomatch
