// CSR graph of a triangle mesh for the geodesic computations of section 3
// (LSD preparation, geodesic sums, curvature bands).
#include "topomatch/geodesic/mesh_graph.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <cassert>
#include <cmath>

namespace topomatch {

MeshGraph mesh_graph(const Mesh& mesh) {
  assert(!mesh.has_garbage());
  MeshGraph g;
  const std::size_t n = mesh.number_of_vertices();
  g.offsets.assign(n + 1, 0);
  g.areas.assign(n, 0.0);
  g.on_boundary.assign(n, 0);
  g.positions.resize(n);
  g.neighbors.reserve(2 * mesh.number_of_edges());
  g.lengths.reserve(2 * mesh.number_of_edges());

  for (VertexIndex v : mesh.vertices()) {
    const Point3& p = mesh.point(v);
    g.positions[v.idx()] = {p.x(), p.y(), p.z()};
  }
  // Smallest edge length kept positive, relative to the mesh size, so that
  // Dijkstra's order is strict even across duplicated vertices.
  double longest = 0.0;
  for (auto e : mesh.edges()) {
    longest = std::max(longest, std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1)))));
  }
  const double floor_length = std::max(longest * 1e-12, 1e-300);

  std::vector<std::uint32_t> ring;
  for (VertexIndex v : mesh.vertices()) {
    g.offsets[v.idx()] = static_cast<std::uint32_t>(g.neighbors.size());
    const auto h0 = mesh.halfedge(v);
    if (h0 == Mesh::null_halfedge()) continue;
    // Incoming halfedges in circulation order; consecutive sources share
    // face(h). A border halfedge marks the gap of an open ring: start after it.
    ring.clear();
    std::size_t start = 0;
    bool open = false;
    std::size_t i = 0;
    for (auto h : CGAL::halfedges_around_target(h0, mesh)) {
      ring.push_back(mesh.source(h).idx());
      if (mesh.is_border(h)) {
        open = true;
        start = i + 1;
      }
      ++i;
    }
    g.on_boundary[v.idx()] = open ? 1 : 0;
    const Point3& pv = mesh.point(v);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t u = ring[(start + k) % ring.size()];
      g.neighbors.push_back(u);
      const double len = std::sqrt(CGAL::squared_distance(pv, mesh.point(VertexIndex(u))));
      g.lengths.push_back(std::max(len, floor_length));
    }
  }
  g.offsets[n] = static_cast<std::uint32_t>(g.neighbors.size());

  for (FaceIndex f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const auto a = mesh.target(h), b = mesh.target(mesh.next(h)), c = mesh.source(h);
    const double area = std::sqrt(CGAL::squared_area(mesh.point(a), mesh.point(b), mesh.point(c)));
    g.total_area += area;
    for (auto w : {a, b, c}) g.areas[w.idx()] += area / 3.0;
  }
  return g;
}

}  // namespace topomatch
