// Meshing of the generated shapes: the one translation unit that
// instantiates CGAL's surface mesher and isotropic remeshing. The shapes are
// test inputs for the Reeb-graph matcher of Tam, Lau & Ngo (CGI 2004); the
// implicit functions themselves are in shape_field.cpp.
//
// Pipeline: Delaunay-refinement surface mesher (Boissonnat-Oudot, CGAL
// Surface_mesher) on the implicit function at a resolution fine enough for the
// thinnest tube, so the topology is right; then isotropic remeshing to the edge
// length that gives the target vertex count, projecting every moved or new
// vertex back onto the exact implicit surface, with secant trials on the edge
// length (and edge splits when the count jumps past the target); finally
// checks that the result is closed, one component, of the designed genus, and
// has every tip.
#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include "shape_field.hpp"

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Robust_circumcenter_traits_3.h>
#include <CGAL/Surface_mesh_cell_base_3.h>
#include <CGAL/Surface_mesh_vertex_base_3.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/make_surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace topomatch {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::ShapeField;
using detail::ShapeSpec;
using detail::Vec3;

/// A vertex or cell base that carries a time stamp: CGAL then orders and
/// hashes handles by creation order instead of memory address (as Mesh_3
/// does), which makes the surface mesher's refinement order, and so its
/// output, the same on every call.
template <class Base>
struct WithTimeStamp : Base {
  template <class Tds>
  struct Rebind_TDS {
    using Other = WithTimeStamp<typename Base::template Rebind_TDS<Tds>::Other>;
  };
  using Base::Base;
  using Has_timestamp = CGAL::Tag_true;
  std::size_t time_stamp() const { return time_stamp_; }
  void set_time_stamp(const std::size_t& stamp) { time_stamp_ = stamp; }

private:
  std::size_t time_stamp_ = static_cast<std::size_t>(-1);
};

// Surface_mesh_default_triangulation_3 with time-stamped elements.
using MesherKernel = CGAL::Robust_circumcenter_traits_3<CGAL::Exact_predicates_inexact_constructions_kernel>;
using MesherVertexBase = WithTimeStamp<CGAL::Surface_mesh_vertex_base_3<MesherKernel>>;
using MesherCellBase = WithTimeStamp<CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
    MesherKernel, CGAL::Surface_mesh_cell_base_3<MesherKernel>>>;
using Triangulation = CGAL::Delaunay_triangulation_3<
    MesherKernel, CGAL::Triangulation_data_structure_3<MesherVertexBase, MesherCellBase>>;
using Complex = CGAL::Complex_2_in_triangulation_3<Triangulation>;
using MesherTraits = Triangulation::Geom_traits;
using MesherPoint = MesherTraits::Point_3;

/// The implicit function as the surface mesher wants it.
struct MesherFunction {
  const ShapeField* field;
  MesherTraits::FT operator()(const MesherPoint& p) const { return field->value({p.x(), p.y(), p.z()}); }
};
using ImplicitSurface = CGAL::Implicit_surface_3<MesherTraits, MesherFunction>;

/// Moves remeshed vertices onto the exact implicit surface instead of the
/// faceted input (no AABB tree needed, and a 100k mesh is as smooth as the
/// function).
struct ProjectToField {
  const Mesh* mesh;
  const ShapeField* field;
  Point3 operator()(VertexIndex v) const {
    const Point3& p = mesh->point(v);
    const Vec3 q = detail::projected_to_surface(*field, {p.x(), p.y(), p.z()});
    return {q[0], q[1], q[2]};
  }
};

/// Edge length of an equilateral mesh with `vertices` vertices over `area`:
/// each vertex takes (sqrt(3)/2) L^2.
double edge_length_for(double area, double vertices) { return std::sqrt(2.0 * area / (std::sqrt(3.0) * vertices)); }

/// The surface mesher's output with a Delaunay-ball radius bound fine enough
/// for the thinnest tube of the shape.
Mesh initial_mesh(const ShapeSpec& spec, double radius_bound) {
  // Seeds closer than the target size would force the mesher to refine
  // around them (it never removes a vertex), so near-duplicates are dropped.
  std::vector<MesherPoint> seeds;
  const double min_gap2 = radius_bound * radius_bound;
  for (const Vec3& s : spec.surface_seeds) {
    const MesherPoint p(s[0], s[1], s[2]);
    bool far = true;
    for (const MesherPoint& q : seeds) far = far && CGAL::squared_distance(p, q) >= min_gap2;
    if (far) seeds.push_back(p);
  }
  // One by one: the range insert shuffles with CGAL's process-wide random
  // generator, which would make a second call in a process differ.
  Triangulation triangulation;
  for (const MesherPoint& p : seeds) triangulation.insert(p);
  Complex complex(triangulation);
  const MesherPoint centre(spec.inside_point[0], spec.inside_point[1], spec.inside_point[2]);
  const ImplicitSurface surface(MesherFunction{&spec.field},
                                MesherTraits::Sphere_3(centre, spec.bounding_radius * spec.bounding_radius), 1e-4);
  const CGAL::Surface_mesh_default_criteria_3<Triangulation> criteria(30.0, radius_bound, 0.3 * radius_bound);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag(), 0);

  CGAL::Surface_mesh<MesherPoint> meshed;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, meshed);
  Mesh mesh;
  std::vector<VertexIndex> index(meshed.number_of_vertices());
  for (const auto v : meshed.vertices()) {
    const MesherPoint& p = meshed.point(v);
    index[v.idx()] = mesh.add_vertex(Point3(p.x(), p.y(), p.z()));
  }
  for (const auto f : meshed.faces()) {
    std::vector<VertexIndex> corners;
    for (const auto v : CGAL::vertices_around_face(meshed.halfedge(f), meshed)) corners.push_back(index[v.idx()]);
    mesh.add_face(corners);
  }
  return mesh;
}

void remesh(Mesh& mesh, const ShapeField& field, double edge_length, unsigned iterations) {
  PMP::isotropic_remeshing(faces(mesh), edge_length, mesh,
                           CGAL::parameters::number_of_iterations(iterations)
                               .projection_functor(ProjectToField{&mesh, &field}));
  mesh.collect_garbage();
}

/// Splits the longest edges of `mesh` once each so that it gets `target`
/// vertices (each split adds one), and moves the new vertices onto the
/// surface. Only a few percent of the edges are split.
void topped_up(Mesh& mesh, const ShapeField& field, std::size_t target) {
  const std::size_t have = mesh.number_of_vertices();
  if (have >= target) return;
  std::vector<std::pair<double, Mesh::Edge_index>> by_length;
  for (const auto e : mesh.edges())
    by_length.emplace_back(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))), e);
  const std::size_t count = std::min(target - have, by_length.size() / 4);
  if (count == 0) return;
  std::nth_element(by_length.begin(), by_length.begin() + static_cast<std::ptrdiff_t>(count - 1), by_length.end(),
                   std::greater<>());
  std::vector<Mesh::Edge_index> longest;
  for (std::size_t i = 0; i < count; ++i) longest.push_back(by_length[i].second);
  // Just under the shortest chosen edge, so each chosen edge splits once
  // (its halves are shorter) and no other edge splits.
  const double threshold = 0.999 * std::sqrt(by_length[count - 1].first);
  PMP::split_long_edges(longest, threshold, mesh);
  const ProjectToField project{&mesh, &field};
  for (const VertexIndex v : mesh.vertices())
    if (static_cast<std::size_t>(v.idx()) >= have) mesh.point(v) = project(v);
}

int euler_genus(const Mesh& mesh) {
  const long long chi = static_cast<long long>(mesh.number_of_vertices()) -
                        static_cast<long long>(mesh.number_of_edges()) +
                        static_cast<long long>(mesh.number_of_faces());
  return static_cast<int>((2 - chi) / 2);
}

/// Empty when `mesh` is closed, one component, of the designed genus;
/// otherwise what is wrong.
std::string mesh_defect(Mesh& mesh, int genus) {
  if (mesh.number_of_faces() == 0) return "no faces";
  if (!CGAL::is_triangle_mesh(mesh)) return "not a triangle mesh";
  if (!CGAL::is_closed(mesh)) return "not closed";
  auto component = mesh.add_property_map<FaceIndex, std::size_t>("f:gen_component", 0).first;
  const std::size_t components = PMP::connected_components(mesh, component);
  mesh.remove_property_map(component);
  if (components != 1) return std::to_string(components) + " components";
  if (euler_genus(mesh) != genus)
    return "genus " + std::to_string(euler_genus(mesh)) + " instead of " + std::to_string(genus);
  return {};
}

/// The fillet of limb `i` (see FeaturePoint::fillet). Vertex indices as in
/// the collected mesh, the same numbering as MeshGraph.
std::vector<std::uint32_t> fillet_vertices(const Mesh& mesh, const ShapeField& field, std::size_t i) {
  const detail::Limb& limb = field.limbs[i];
  const double reach2 = 9.0 * limb.radius * limb.radius;
  const double blend = field.junction_blend_fraction * limb.radius;
  // Per vertex near the attachment: body field minus limb field (NaN
  // elsewhere), evaluated once and read by the vertex and the edge tests.
  std::vector<double> gap(mesh.number_of_vertices(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::uint32_t> fillet;
  for (const VertexIndex v : mesh.vertices()) {
    const Point3& q = mesh.point(v);
    const Vec3 p{q.x(), q.y(), q.z()};
    const double x = p[0] - limb.attachment[0], y = p[1] - limb.attachment[1], z = p[2] - limb.attachment[2];
    if (x * x + y * y + z * z > reach2) continue;
    const double g = field.body_value(p) - field.limb_value(i, p);
    gap[v.idx()] = g;
    if (std::abs(g) < blend) fillet.push_back(static_cast<std::uint32_t>(v.idx()));
  }
  for (const auto e : mesh.edges()) {
    const double ga = gap[mesh.vertex(e, 0).idx()], gb = gap[mesh.vertex(e, 1).idx()];
    if (std::isnan(ga) || std::isnan(gb) || (ga < 0.0) == (gb < 0.0)) continue;
    fillet.push_back(static_cast<std::uint32_t>(mesh.vertex(e, 0).idx()));
    fillet.push_back(static_cast<std::uint32_t>(mesh.vertex(e, 1).idx()));
  }
  std::sort(fillet.begin(), fillet.end());
  fillet.erase(std::unique(fillet.begin(), fillet.end()), fillet.end());
  return fillet;
}

std::uint32_t nearest_vertex(const Mesh& mesh, const Vec3& p) {
  std::uint32_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const VertexIndex v : mesh.vertices()) {
    const Point3& q = mesh.point(v);
    const double d2 = (q.x() - p[0]) * (q.x() - p[0]) + (q.y() - p[1]) * (q.y() - p[1]) + (q.z() - p[2]) * (q.z() - p[2]);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<std::uint32_t>(v.idx());
    }
  }
  return best;
}

/// Empty when every truth tip has a mesh vertex within `tolerance`: a
/// limb the mesher missed would leave the genus intact but not the tip.
std::string missing_tip(const Mesh& mesh, const ShapeSpec& spec, double tolerance) {
  for (std::size_t i = 0; i < spec.tips.size(); ++i) {
    const Point3& q = mesh.point(VertexIndex(nearest_vertex(mesh, spec.tips[i])));
    const Vec3& p = spec.tips[i];
    const double d = std::sqrt((q.x() - p[0]) * (q.x() - p[0]) + (q.y() - p[1]) * (q.y() - p[1]) +
                               (q.z() - p[2]) * (q.z() - p[2]));
    if (d > tolerance) return "no vertex within " + std::to_string(tolerance) + " of tip " + std::to_string(i);
  }
  return {};
}

// One function on purpose: the marching of the field, the repair of the
// result and the tip check are one sequence over the same grid and mesh,
// read top to bottom.
Expected<GeneratedShape> meshed_shape(const ShapeSpec& spec, const ShapeOptions& options) {
  const double target = static_cast<double>(options.target_vertices);
  // A Delaunay-ball radius of one tube radius already gives every tube the
  // right topology (checked below, with finer retries); the remesher then
  // supplies the resolution. Half the radius would cost 5x the time.
  double radius_bound = std::min(spec.finest_feature, 0.1 * spec.bounding_radius);
  Mesh mesh;
  std::string defect = "not meshed";
  for (int attempt = 0; attempt < 3 && !defect.empty(); ++attempt, radius_bound *= 0.6) {
    mesh = initial_mesh(spec, radius_bound);
    defect = mesh_defect(mesh, spec.genus);
    if (defect.empty()) defect = missing_tip(mesh, spec, 2.0 * radius_bound);
  }
  if (!defect.empty())
    return make_error(ErrorCode::internal_error, "surface mesher output for " + std::string(to_string(options.kind)) +
                                                     ": " + defect);

  // Each trial remeshes the mesher's output afresh: remeshing a remeshed
  // mesh again depends on its history (the split and collapse thresholds
  // leave slack). From a coarse start the remesher settles about 17% above
  // the equilateral rule, hence the first factor; further trials take secant
  // steps in log-log space on the counts measured. From a very coarse start
  // the count can jump (all edges are split the same number of times), so
  // when no trial lands within 2% the best one below the target is topped up
  // by splitting its longest edges.
  const Mesh start = mesh;
  double edge_length = 1.08 * edge_length_for(PMP::area(start), target);
  double slope = -2.0;
  double best_error = std::numeric_limits<double>::infinity();
  double chosen_length = edge_length;
  std::optional<Mesh> below;  // the trial with the most vertices under the target
  double below_length = 0.0;
  double previous_length = 0.0;
  double previous_got = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    Mesh candidate = start;
    remesh(candidate, spec.field, edge_length, 3);
    const double got = static_cast<double>(candidate.number_of_vertices());
    const double error = std::abs(got - target) / target;
    if (got < target && (!below || got > static_cast<double>(below->number_of_vertices()))) {
      below = candidate;
      below_length = edge_length;
    }
    if (error < best_error) {
      best_error = error;
      chosen_length = edge_length;
      mesh = std::move(candidate);
    }
    if (error < 0.02) break;
    if (trial > 0) {
      const double measured = std::log(got / previous_got) / std::log(edge_length / previous_length);
      if (std::isfinite(measured)) slope = std::clamp(measured, -3.0, -1.0);
    }
    previous_length = edge_length;
    previous_got = got;
    edge_length *= std::exp(std::log(target / got) / slope);
  }
  if (best_error >= 0.02 && below) {
    mesh = std::move(*below);
    chosen_length = below_length;
    topped_up(mesh, spec.field, options.target_vertices);
  }
  defect = mesh_defect(mesh, spec.genus);
  if (defect.empty()) defect = missing_tip(mesh, spec, 2.0 * chosen_length);
  if (!defect.empty())
    return make_error(ErrorCode::internal_error, "remeshed " + std::string(to_string(options.kind)) + ": " + defect);

  GeneratedShape shape;
  shape.truth.genus = spec.genus;
  for (std::size_t i = 0; i < spec.tips.size(); ++i) {
    FeaturePoint tip;
    tip.position = spec.tips[i];
    tip.vertex = nearest_vertex(mesh, spec.tips[i]);
    tip.limb = spec.tip_limbs[i];
    if (tip.limb >= 0) tip.limb_length = spec.field.limbs[static_cast<std::size_t>(tip.limb)].length;
    shape.truth.tips.push_back(tip);
  }
  for (std::size_t i = 0; i < spec.junctions.size(); ++i) {
    FeaturePoint junction;
    junction.position = spec.junctions[i];
    junction.vertex = nearest_vertex(mesh, spec.junctions[i]);
    junction.limb = static_cast<int>(i);
    junction.limb_length = spec.field.limbs[i].length;
    junction.fillet = fillet_vertices(mesh, spec.field, i);
    shape.truth.junctions.push_back(junction);
  }
  shape.truth.vertices = mesh.number_of_vertices();
  shape.truth.faces = mesh.number_of_faces();
  shape.mesh = std::move(mesh);
  return shape;
}

}  // namespace

Expected<GeneratedShape> generate_shape(const ShapeOptions& options) {
  auto spec = detail::shape_spec(options);
  if (!spec) return std::unexpected(spec.error());
  try {
    return meshed_shape(*spec, options);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error,
                      "meshing " + std::string(to_string(options.kind)) + " failed in CGAL: " + e.what());
  }
}

}  // namespace topomatch
