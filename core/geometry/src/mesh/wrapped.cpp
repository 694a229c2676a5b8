#include "wrapped.hpp"

#include "topomatch/base/cpu_budget.hpp"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <string>

namespace topomatch::detail {

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

/// Why a wrap was stopped from inside CGAL's flood fill.
struct WrapStopped {
  ErrorCode code;
  std::string message;
};

/// Checks the budget every few hundred facets and counts the Steiner
/// points (each one a vertex of the wrap to be): throwing is the only way
/// out of alpha_wrap_3's loop.
struct BoundedWrapVisitor : CGAL::Alpha_wraps_3::internal::Wrapping_default_visitor {
  const CpuBudget* budget = nullptr;
  std::size_t max_vertices = 0;
  std::size_t facets = 0, steiner = 0;

  template <class Wrapper, class Facet>
  void before_facet_treatment(const Wrapper&, const Facet&) {
    if (budget && ++facets % 256 == 0 && budget->exceeded())
      throw WrapStopped{ErrorCode::budget_exceeded, "the CPU budget ran out while wrapping the model's parts"};
  }
  template <class Wrapper, class VertexHandle>
  void after_Steiner_point_insertion(const Wrapper&, VertexHandle) {
    if (++steiner > max_vertices)
      throw WrapStopped{ErrorCode::mesh_too_large, "the wrap of the model's parts would have over " +
                                                       std::to_string(max_vertices) + " vertices"};
  }
};

}  // namespace

Expected<Wrapped> wrapped_triangles(const std::vector<Point3>& points,
                                    const std::vector<std::vector<std::size_t>>& triangles, const CpuBudget* budget,
                                    std::size_t max_vertices) {
  if (points.empty() || triangles.empty()) return make_error(ErrorCode::too_few_faces, "nothing to wrap");
  const auto box = CGAL::bbox_3(points.begin(), points.end());
  const double dx = box.xmax() - box.xmin(), dy = box.ymax() - box.ymin(), dz = box.zmax() - box.zmin();
  const double diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
    return make_error(ErrorCode::zero_area, "the model has no extent to wrap");
  Wrapped out;
  out.alpha = diagonal / wrap_alpha_divisor;
  out.offset = out.alpha * wrap_offset_fraction;
  BoundedWrapVisitor visitor;
  visitor.budget = budget;
  visitor.max_vertices = max_vertices;
  try {
    // The wrap needs exact predicates (with the mesh's plain double kernel it
    // loops on touching coplanar parts, or divides by zero in a flat cell).
    std::vector<Epick::Point_3> exact_points;
    exact_points.reserve(points.size());
    for (const Point3& p : points) exact_points.emplace_back(p.x(), p.y(), p.z());
    // Each triangle starts at its least shared corner. Written against a fan
    // of thousands of triangles on one edge whose search tree overflowed the
    // stack; it did not cure that (read_mesh refuses such fans now), but the
    // order of corners moves the wrap by rounding, and the figures of
    // docs/evaluation.md were measured with it.
    std::vector<std::size_t> uses(points.size(), 0);
    for (const auto& t : triangles)
      for (const std::size_t v : t) ++uses[v];
    std::vector<std::array<std::size_t, 3>> rotated;
    rotated.reserve(triangles.size());
    for (const auto& t : triangles) {
      std::size_t first = 0;
      for (std::size_t k = 1; k < 3; ++k)
        if (uses[t[k]] < uses[t[first]]) first = k;
      rotated.push_back({t[first], t[(first + 1) % 3], t[(first + 2) % 3]});
    }
    CGAL::Surface_mesh<Epick::Point_3> wrap;
    CGAL::alpha_wrap_3(exact_points, rotated, out.alpha, out.offset, wrap, CGAL::parameters::default_values(),
                       CGAL::parameters::visitor(visitor));
    CGAL::copy_face_graph(wrap, out.mesh, CGAL::parameters::default_values(),
                          CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, out.mesh)));
  } catch (const WrapStopped& stopped) {
    return make_error(stopped.code, stopped.message);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::unrepairable_mesh, std::string("wrapping the model's parts failed: ") + e.what());
  }
  // Parts further apart than alpha stay separate shells: the largest by area
  // is the model (the others are counted as dropped).
  // Scratch property maps are removed again: the caller keeps and copies the mesh.
  auto shell = out.mesh.add_property_map<Mesh::Face_index, std::size_t>("f:shell").first;
  out.shells = static_cast<std::uint32_t>(CGAL::Polygon_mesh_processing::connected_components(out.mesh, shell));
  out.mesh.remove_property_map(shell);
  if (out.shells > 1) {
    const double whole = CGAL::Polygon_mesh_processing::area(out.mesh);
    auto face_area = out.mesh.add_property_map<Mesh::Face_index, double>("f:area").first;
    for (const auto f : out.mesh.faces()) face_area[f] = CGAL::Polygon_mesh_processing::face_area(f, out.mesh);
    CGAL::Polygon_mesh_processing::keep_largest_connected_components(out.mesh, 1,
                                                                     CGAL::parameters::face_size_map(face_area));
    out.mesh.remove_property_map(face_area);
    out.mesh.collect_garbage();
    out.dropped_area = whole - CGAL::Polygon_mesh_processing::area(out.mesh);
  }
  if (out.mesh.number_of_faces() < 4 || !CGAL::is_closed(out.mesh))
    return make_error(ErrorCode::unrepairable_mesh, "the wrap of the model's parts is not a closed surface");
  if (!CGAL::Polygon_mesh_processing::is_outward_oriented(out.mesh))
    CGAL::Polygon_mesh_processing::reverse_face_orientations(out.mesh);
  return out;
}

}  // namespace topomatch::detail
