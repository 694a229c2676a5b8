#include "topomatch/mesh/remeshed.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <utility>

namespace topomatch {

Expected<Mesh> remeshed(const Mesh& mesh, double edge_factor) {
  if (!(edge_factor >= 0.25 && edge_factor <= 4.0))
    return make_error(ErrorCode::bad_parameter, "the remeshing edge factor must be in [0.25, 4]");
  if (!CGAL::is_triangle_mesh(mesh)) return make_error(ErrorCode::descriptor_failed, "remeshing needs a triangle mesh");
  std::optional<Mesh> copied;
  try {
    copied.emplace(mesh);
    Mesh& out = *copied;
    double total = 0.0;
    for (const auto e : out.edges())
      total += std::sqrt(CGAL::squared_distance(out.point(out.vertex(e, 0)), out.point(out.vertex(e, 1))));
    if (out.number_of_edges() == 0) return make_error(ErrorCode::descriptor_failed, "remeshing needs edges");
    const double target = edge_factor * total / static_cast<double>(out.number_of_edges());
    CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(out), target, out,
                                                       CGAL::parameters::number_of_iterations(3));
    out.collect_garbage();
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("remeshing failed: ") + e.what());
  }
  if (!CGAL::is_valid_polygon_mesh(*copied) || copied->number_of_faces() < 4)
    return make_error(ErrorCode::descriptor_failed, "remeshing did not give a valid mesh");
  return std::move(*copied);
}

}  // namespace topomatch
