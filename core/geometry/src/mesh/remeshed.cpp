#include "topomatch/mesh/remeshed.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace topomatch {

namespace {

/// Every triangle split into four at its edges' midpoints: the same surface,
/// point for point, with four times the faces. `mesh` has no removed
/// elements (its indices run from 0).
Mesh midpoint_subdivided(const Mesh& mesh) {
  Mesh out;
  out.reserve(mesh.number_of_vertices() + mesh.number_of_edges(), 2 * mesh.number_of_edges() + 3 * mesh.number_of_faces(),
              4 * mesh.number_of_faces());
  for (const auto v : mesh.vertices()) out.add_vertex(mesh.point(v));
  std::vector<Mesh::Vertex_index> middle(mesh.number_of_edges());
  for (const auto e : mesh.edges())
    middle[e.idx()] = out.add_vertex(CGAL::midpoint(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  for (const auto f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const auto a = Mesh::Vertex_index(mesh.source(h).idx()), b = Mesh::Vertex_index(mesh.target(h).idx()),
               c = Mesh::Vertex_index(mesh.target(mesh.next(h)).idx());
    const auto ab = middle[mesh.edge(h).idx()], bc = middle[mesh.edge(mesh.next(h)).idx()],
               ca = middle[mesh.edge(mesh.prev(h)).idx()];
    out.add_face(a, ab, ca);
    out.add_face(ab, b, bc);
    out.add_face(ca, bc, c);
    out.add_face(ab, bc, ca);
  }
  return out;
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
  const double target = edge_factor * total / static_cast<double>(mesh.number_of_edges());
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

Expected<Mesh> refined(const Mesh& mesh, std::size_t target_vertices) {
  if (target_vertices < 4) return make_error(ErrorCode::bad_parameter, "refining needs a target of at least 4 vertices");
  if (!CGAL::is_triangle_mesh(mesh)) return make_error(ErrorCode::descriptor_failed, "refining needs a triangle mesh");
  Mesh out = mesh;
  out.collect_garbage();
  // Bounded: each pass multiplies the faces by four.
  for (int pass = 0; pass < 8 && 2 * out.number_of_vertices() < target_vertices; ++pass) out = midpoint_subdivided(out);
  if (!CGAL::is_valid_polygon_mesh(out)) return make_error(ErrorCode::descriptor_failed, "refining did not give a valid mesh");
  return out;
}

}  // namespace topomatch
