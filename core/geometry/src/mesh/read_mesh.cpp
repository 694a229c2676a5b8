// Mesh input, repair half (the paper's section 5 assumes clean closed
// triangle meshes). The parsers (polygon_soup.cpp) give a polygon
// soup; here it goes through CGAL's soup path: merge duplicate points, drop
// degenerate and duplicate polygons, triangulate (polygon_triangles.cpp), orient (splitting
// non-manifold vertices), then either wrap a soup of several parts or no
// manifold (wrapped.cpp) or keep its largest component by area, convert to a
// Surface_mesh, orient outward when closed, and measure. Every CGAL call is
// inside one try block: nothing CGAL throws leaves core.
#include "mesh_measure.hpp"
#include "polygon_soup.hpp"
#include "polygon_triangles.hpp"
#include "simplified_triangles.hpp"
#include "wrapped.hpp"
#include "topomatch/base/cpu_budget.hpp"
#include "topomatch/base/read_file.hpp"
#include "topomatch/mesh/read_mesh.hpp"

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string_view>
#include <system_error>
#include <unordered_map>

namespace topomatch {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Points = std::vector<Point3>;
using Polygons = std::vector<std::vector<std::size_t>>;

/// Removes repeated consecutive corners (including last == first); returns how
/// many polygons fell below 3 corners and were dropped.
std::size_t drop_collapsed_polygons(Polygons& polygons) {
  std::size_t dropped = 0;
  std::erase_if(polygons, [&](std::vector<std::size_t>& polygon) {
    const auto end = std::unique(polygon.begin(), polygon.end());
    polygon.erase(end, polygon.end());
    while (polygon.size() > 1 && polygon.back() == polygon.front()) polygon.pop_back();
    const bool collapsed = polygon.size() < 3;
    dropped += collapsed ? 1 : 0;
    return collapsed;
  });
  return dropped;
}

struct PairHash {
  std::size_t operator()(const std::pair<std::size_t, std::size_t>& e) const noexcept {
    return std::hash<std::size_t>()(e.first * 0x9E3779B97F4A7C15ull ^ e.second);
  }
};

/// Merges vertices at exactly the same position when they lie on an open
/// edge: a surface cut into pieces along seams (per-face vertex copies, STL
/// style) is stitched back. Duplicates inside closed parts of the surface are
/// left alone: they are distinct vertices that happen to touch (a hand resting
/// on a hip), and merging them would glue two sheets together. Returns how
/// many vertices were merged away.
std::size_t merge_seam_duplicates(Points& points, Polygons& polygons) {
  std::unordered_map<std::pair<std::size_t, std::size_t>, std::uint32_t, PairHash> edge_uses;
  edge_uses.reserve(polygons.size() * 3);
  for (const auto& polygon : polygons)
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const std::size_t a = polygon[k];
      const std::size_t b = polygon[(k + 1) % polygon.size()];
      ++edge_uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<bool> on_boundary(points.size(), false);
  for (const auto& [edge, uses] : edge_uses)
    if (uses == 1) on_boundary[edge.first] = on_boundary[edge.second] = true;

  std::vector<std::size_t> order;
  for (std::size_t v = 0; v < points.size(); ++v)
    if (on_boundary[v]) order.push_back(v);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a] < points[b] || (points[a] == points[b] && a < b);
  });
  std::vector<std::size_t> target(points.size());
  std::iota(target.begin(), target.end(), std::size_t{0});
  std::size_t merged = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (points[order[i]] != points[order[i - 1]]) continue;
    target[order[i]] = target[order[i - 1]];
    ++merged;
  }
  if (merged == 0) return 0;
  for (auto& polygon : polygons)
    for (std::size_t& v : polygon) v = target[v];
  return merged;
}

/// Drops triangles that repeat another's corners, in either orientation;
/// returns how many. (CGAL's merge_duplicate_polygons_in_polygon_soup does the
/// same for any polygon, with tree sets: several times slower.)
std::size_t drop_duplicate_triangles(Polygons& triangles) {
  std::vector<std::pair<std::array<std::size_t, 3>, std::size_t>> keys(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    std::array<std::size_t, 3> key{triangles[f][0], triangles[f][1], triangles[f][2]};
    std::sort(key.begin(), key.end());
    keys[f] = {key, f};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<bool> duplicate(triangles.size(), false);
  std::size_t count = 0;
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (keys[k].first == keys[k - 1].first) {
      duplicate[keys[k].second] = true;
      ++count;
    }
  if (count == 0) return 0;
  std::size_t f = 0;
  std::erase_if(triangles, [&](const auto&) { return duplicate[f++]; });
  return count;
}

/// True when the triangles already form a consistently oriented manifold
/// (each directed edge once, the faces around each vertex one fan), so that
/// CGAL's orient_polygon_soup can be skipped. O(F log F), no tree sets.
bool is_oriented_manifold(std::size_t point_count, const Polygons& triangles) {
  std::vector<std::uint64_t> directed;
  directed.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (std::size_t k = 0; k < 3; ++k) directed.push_back(std::uint64_t{t[k]} * point_count + t[(k + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;

  // Corners grouped by vertex: (next corner, previous corner) of each triangle.
  std::vector<std::size_t> start(point_count + 1, 0);
  for (const auto& t : triangles)
    for (const std::size_t v : t) ++start[v + 1];
  for (std::size_t v = 0; v < point_count; ++v) start[v + 1] += start[v];
  std::vector<std::pair<std::size_t, std::size_t>> corners(start.back());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const auto& t : triangles)
    for (std::size_t k = 0; k < 3; ++k) corners[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};

  std::vector<bool> reached;
  for (std::size_t v = 0; v < point_count; ++v) {
    const auto first = corners.begin() + static_cast<std::ptrdiff_t>(start[v]);
    const auto last = corners.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    const auto degree = static_cast<std::size_t>(last - first);
    if (degree == 0) continue;
    std::sort(first, last);  // by the outgoing neighbour, unique per vertex
    // The corner after (out, in) around v is the one whose out is `in`.
    const auto after = [&](std::size_t in) {
      const auto it = std::lower_bound(first, last, std::pair<std::size_t, std::size_t>{in, 0});
      return (it != last && it->first == in) ? it : last;
    };
    // A fan that ends at a boundary starts at the corner no other corner leads to.
    auto walk_start = first;
    std::size_t fan_starts = 0;
    reached.assign(degree, false);
    for (auto c = first; c != last; ++c) {
      const auto next = after(c->second);
      if (next != last) reached[static_cast<std::size_t>(next - first)] = true;
    }
    for (std::size_t i = 0; i < degree; ++i)
      if (!reached[i]) {
        ++fan_starts;
        walk_start = first + static_cast<std::ptrdiff_t>(i);
      }
    if (fan_starts > 1) return false;
    std::size_t visited = 0;
    for (auto c = walk_start; c != last && visited <= degree;) {
      ++visited;
      c = after(c->second);
      if (c == walk_start) break;
    }
    if (visited != degree) return false;
  }
  return true;
}

/// Work allowed for ear clipping in one mesh, as the sum of corners^2 over
/// its non-convex polygons: a single non-convex polygon of up to 16,384
/// corners, which reads in about a second (docs/mesh-input.md, "Speed").
/// Real files hold convex n-gons (split in linear time) or small non-convex
/// ones; a hostile file with a million-corner star must not take hours.
constexpr std::uint64_t max_ear_clipping_work = std::uint64_t{1} << 28;

struct Triangulated {
  std::uint64_t split = 0;              ///< polygons of 4 or more corners turned into triangles
  std::uint64_t degenerate = 0;         ///< polygons with no area, dropped
  std::uint64_t self_intersecting = 0;  ///< polygons that cross themselves in their plane
};

/// Splits polygons into triangles that cover each polygon exactly, wound like
/// it (polygon_triangles.hpp: quads along the shorter inside diagonal, convex
/// polygons as zigzag strips, others ear-clipped on their best-fit plane). Error
/// mesh_too_large when the non-convex polygons exceed max_ear_clipping_work.
Expected<Triangulated> triangulate(const Points& points, Polygons& polygons) {
  Triangulated out;
  std::uint64_t work_left = max_ear_clipping_work;
  Polygons triangles;
  triangles.reserve(polygons.size());
  std::vector<std::array<double, 3>> corners;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    auto& polygon = polygons[f];
    if (polygon.size() == 3) {
      triangles.push_back(std::move(polygon));
      continue;
    }
    corners.clear();
    for (const std::size_t v : polygon) corners.push_back({points[v].x(), points[v].y(), points[v].z()});
    const detail::PolygonTriangles split = detail::polygon_triangles(corners, work_left);
    switch (split.shape) {
      case detail::PolygonShape::degenerate: ++out.degenerate; continue;
      case detail::PolygonShape::too_complex:
        return make_error(ErrorCode::mesh_too_large,
                          "polygon " + std::to_string(f) + ": non-convex with " + std::to_string(polygon.size()) +
                              " corners, over the triangulation limit (the squared corner counts of non-convex "
                              "polygons may add up to " + std::to_string(max_ear_clipping_work) +
                              ": one polygon of 16384 corners)");
      case detail::PolygonShape::self_intersecting: ++out.self_intersecting; break;
      case detail::PolygonShape::convex:
      case detail::PolygonShape::non_convex: break;
    }
    work_left -= split.work;
    ++out.split;
    for (const auto& t : split.triangles) triangles.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
  }
  polygons = std::move(triangles);
  return out;
}

/// Zero area up to rounding: twice the area below 1e-12 of the longest edge squared.
bool is_degenerate(const Point3& a, const Point3& b, const Point3& c) {
  const double twice_area_sq = CGAL::cross_product(b - a, c - a).squared_length();
  const double longest_sq =
      std::max({CGAL::squared_distance(a, b), CGAL::squared_distance(b, c), CGAL::squared_distance(c, a)});
  return longest_sq == 0.0 || twice_area_sq <= 1e-24 * longest_sq * longest_sq;
}

double triangle_area(const Points& points, const std::vector<std::size_t>& t) {
  return 0.5 * std::sqrt(CGAL::cross_product(points[t[1]] - points[t[0]], points[t[2]] - points[t[0]]).squared_length());
}

std::size_t root(std::vector<std::size_t>& parent, std::size_t v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

/// Connected components of the triangles through shared vertices: the
/// component id of each triangle, and the number of components.
std::pair<std::vector<std::size_t>, std::size_t> triangle_components(std::size_t point_count, const Polygons& triangles) {
  std::vector<std::size_t> parent(point_count);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  for (const auto& t : triangles)
    for (std::size_t k = 1; k < t.size(); ++k) {
      const std::size_t a = root(parent, t[0]);
      const std::size_t b = root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::size_t> id_of_root(point_count, std::numeric_limits<std::size_t>::max());
  std::vector<std::size_t> component(triangles.size());
  std::size_t count = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const std::size_t r = root(parent, triangles[f][0]);
    if (id_of_root[r] == std::numeric_limits<std::size_t>::max()) id_of_root[r] = count++;
    component[f] = id_of_root[r];
  }
  return {std::move(component), count};
}

/// Drops points no triangle uses and renumbers; returns how many were dropped.
std::size_t drop_unused_points(Points& points, Polygons& polygons) {
  constexpr std::size_t unused = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> new_index(points.size(), unused);
  for (const auto& polygon : polygons)
    for (const std::size_t v : polygon) new_index[v] = 0;
  std::size_t next = 0;
  for (std::size_t v = 0; v < points.size(); ++v)
    if (new_index[v] != unused) {
      points[next] = points[v];
      new_index[v] = next++;
    }
  const std::size_t dropped = points.size() - next;
  points.resize(next);
  for (auto& polygon : polygons)
    for (std::size_t& v : polygon) v = new_index[v];
  return dropped;
}

/// True when polygon `after` lists the same positions in the same order as `before`.
bool same_orientation(const Points& points_before, const std::vector<std::size_t>& before, const Points& points_after,
                      const std::vector<std::size_t>& after) {
  if (before.size() != after.size()) return false;
  for (std::size_t k = 0; k < before.size(); ++k)
    if (points_before[before[k]] != points_after[after[k]]) return false;
  return true;
}

}  // namespace

namespace {

using detail::measure;

/// The triangles simplified towards `vertices` vertices by meshoptimizer's
/// edge collapse (simplified_triangles), kept vertices where they were.
void simplify(Points& points, Polygons& triangles, std::size_t vertices) {
  std::vector<float> positions;
  positions.reserve(3 * points.size());
  for (const auto& p : points) {
    positions.push_back(static_cast<float>(p.x()));
    positions.push_back(static_cast<float>(p.y()));
    positions.push_back(static_cast<float>(p.z()));
  }
  std::vector<unsigned int> indices;
  indices.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (const std::size_t v : t) indices.push_back(static_cast<unsigned int>(v));
  triangles = {};
  SimplifiedTriangles kept = simplified_triangles(std::move(indices), positions, points.size(), vertices);
  Points fewer;
  fewer.reserve(kept.source.size());
  for (const std::uint32_t v : kept.source) fewer.push_back(points[v]);
  points = std::move(fewer);
  triangles.reserve(kept.triangles.size());
  for (const auto& t : kept.triangles) triangles.push_back({t[0], t[1], t[2]});
}

/// The soup's points as CGAL points. Squared lengths and cross products of
/// larger coordinates than 1e50 overflow to infinity, and no scanned or
/// modelled object needs them: refused.
Expected<Points> checked_points(const detail::PolygonSoup& soup) {
  constexpr double max_coordinate = 1e50;
  Points points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) {
    if (std::abs(p[0]) > max_coordinate || std::abs(p[1]) > max_coordinate || std::abs(p[2]) > max_coordinate)
      return make_error(ErrorCode::non_finite_coordinates,
                        "vertex " + std::to_string(points.size()) + " has a coordinate beyond 1e50");
    points.emplace_back(p[0], p[1], p[2]);
  }
  return points;
}

/// Seam duplicates merged, collapsed and degenerate faces dropped, polygons
/// triangulated, duplicate triangles and unused points dropped; counted in
/// `report`.
Expected<void> triangulated_soup(Points& points, Polygons& polygons, MeshReport& report, const ReadOptions& options) {
  report.duplicate_vertices_merged = merge_seam_duplicates(points, polygons);
  report.degenerate_faces_removed += drop_collapsed_polygons(polygons);

  std::uint64_t triangles = 0;
  for (const auto& polygon : polygons) triangles += polygon.size() - 2;
  if (triangles > options.max_faces)
    return make_error(ErrorCode::mesh_too_large, std::to_string(triangles) + " triangles after triangulation, over the limit of " +
                                                     std::to_string(options.max_faces));
  auto triangulated = triangulate(points, polygons);
  if (!triangulated) return std::unexpected(triangulated.error());
  report.polygons_triangulated = triangulated->split;
  report.degenerate_faces_removed += triangulated->degenerate;
  if (triangulated->self_intersecting > 0)
    report.warnings.push_back("polygons that cross themselves in their plane: " +
                              std::to_string(triangulated->self_intersecting) + " (their triangles may overlap)");

  const std::size_t before_degenerate = polygons.size();
  std::erase_if(polygons, [&](const auto& t) { return is_degenerate(points[t[0]], points[t[1]], points[t[2]]); });
  report.degenerate_faces_removed += before_degenerate - polygons.size();
  if (polygons.empty()) return make_error(ErrorCode::zero_area, "every face has zero area");
  // Not PMP::repair_polygon_soup: it merges every duplicate point, which glues
  // touching sheets together (see merge_seam_duplicates).
  report.duplicate_faces_removed = drop_duplicate_triangles(polygons);
  drop_unused_points(points, polygons);
  {
    // Input vertices that no face uses any more (as opposed to merged duplicates).
    const std::uint64_t kept = points.size() + report.duplicate_vertices_merged;
    report.isolated_vertices_removed = report.input_vertices > kept ? report.input_vertices - kept : 0;
  }
  return {};
}

/// The most triangles that share one edge (2 in a manifold): past 2 no
/// orientation makes the soup a manifold, and orienting a fan of many
/// triangles on one edge costs the square of their number.
std::size_t most_triangles_on_an_edge(std::size_t point_count, const Polygons& triangles) {
  std::vector<std::uint64_t> edges;
  edges.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint64_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back(std::min(a, b) * point_count + std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::size_t most = 0;
  for (std::size_t i = 0, j = 0; i < edges.size(); i = j) {
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    most = std::max(most, j - i);
  }
  return most;
}

/// More triangles than this on one edge is a fan, not a surface: its wrap
/// tests every fan triangle at every step near the edge (seconds per
/// thousand), and CGAL's search tree over it overflowed the stack at 60,000.
constexpr std::size_t max_triangles_on_an_edge = 64;

Error fan_error(std::size_t fan) {
  return {ErrorCode::unrepairable_mesh, std::to_string(fan) + " triangles share one edge (at most " +
                                            std::to_string(max_triangles_on_an_edge) + "): a fan of faces, not a surface"};
}

/// More triangles than this at one vertex make edge collapse quadratic
/// (meshoptimizer updates every triangle around the vertex at each collapse
/// near it: 120,000 triangles at one vertex took 4 s); a query that is to be
/// simplified is refused past it, before the cost is paid.
constexpr std::size_t max_triangles_at_a_vertex = 8192;

std::size_t most_triangles_at_a_vertex(std::size_t point_count, const Polygons& triangles) {
  std::vector<std::uint32_t> count(point_count, 0);
  std::uint32_t most = 0;
  for (const auto& t : triangles)
    for (const std::size_t v : t) most = std::max(most, ++count[v]);
  return most;
}

/// Above options.simplify_above vertices, the soup simplified towards it
/// before the costly repairs, which then run on the smaller soup. A soup of
/// several parts that is to be wrapped (`may_wrap`) is left whole: edge
/// collapse shrinks small closed parts to nothing (10,000 separate
/// tetrahedra came out as a handful), and the wrap that replaces it has a
/// bounded size of its own, its cost under the same CPU budget.
Expected<void> simplified_soup(Points& points, Polygons& polygons, MeshReport& report, const ReadOptions& options,
                               bool may_wrap) {
  if (options.simplify_above == 0 || points.size() <= options.simplify_above) return {};
  if (may_wrap && triangle_components(points.size(), polygons).second > 1) return {};
  if (const std::size_t hub = most_triangles_at_a_vertex(points.size(), polygons); hub > max_triangles_at_a_vertex)
    return make_error(ErrorCode::unrepairable_mesh,
                      std::to_string(hub) + " triangles meet at one vertex (at most " +
                          std::to_string(max_triangles_at_a_vertex) +
                          " in a query that is simplified): a fan of faces, not a surface");
  const std::size_t before = points.size();
  simplify(points, polygons, options.simplify_above);
  // Edge collapse cannot shrink a soup of separate faces (every edge is a
  // border): refuse it rather than repair hundreds of thousands of pieces.
  if (points.size() > 2 * options.simplify_above)
    return make_error(ErrorCode::mesh_too_large,
                      std::to_string(before) + " vertices could be simplified only to " +
                          std::to_string(points.size()) + ", over twice the limit of " +
                          std::to_string(options.simplify_above) +
                          " (are the faces separate pieces rather than one surface?)");
  report.warnings.push_back("simplified from " + std::to_string(before) + " to " + std::to_string(points.size()) +
                            " vertices before repair and extraction (over the limit for queries, --query-simplify-vertices)");
  if (auto ok = check_budget(options.budget, "simplifying"); !ok) return std::unexpected(ok.error());
  return {};
}

/// Orients a soup that is not already a consistently oriented manifold
/// (the costliest repair, so the caller runs it only then), splitting
/// non-manifold vertices. Whether the result is a polygon mesh; one that is
/// not is an error unless `may_fail` (it is then wrapped).
Expected<bool> oriented_soup(Points& points, Polygons& polygons, MeshReport& report, bool may_fail) {
  const Points points_before = points;
  const Polygons polygons_before = polygons;
  PMP::orient_polygon_soup(points, polygons);
  report.non_manifold_vertices_split = points.size() - points_before.size();
  if (polygons.size() == polygons_before.size()) {
    for (std::size_t f = 0; f < polygons.size() && !report.reoriented; ++f)
      report.reoriented = !same_orientation(points_before, polygons_before[f], points, polygons[f]);
  } else {
    report.reoriented = true;
  }
  const bool manifold = PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (!manifold && !may_fail)
    return make_error(ErrorCode::unrepairable_mesh, "the faces cannot be oriented into a manifold surface");
  return manifold;
}

/// With several connected components, the largest by area only (or an
/// error, without options.keep_largest_component); counted in `report`.
Expected<void> largest_component_only(Points& points, Polygons& polygons, MeshReport& report, const ReadOptions& options,
                                      const std::vector<std::size_t>& component, std::size_t component_count) {
  if (component_count <= 1 || options.keep_parts) return {};
  if (!options.keep_largest_component)
    return make_error(ErrorCode::unrepairable_mesh,
                      std::to_string(component_count) + " connected components (keep_largest_component is off)");
  std::vector<double> area(component_count, 0.0);
  for (std::size_t f = 0; f < polygons.size(); ++f) area[component[f]] += triangle_area(points, polygons[f]);
  const auto largest = static_cast<std::size_t>(std::max_element(area.begin(), area.end()) - area.begin());
  report.components_dropped = static_cast<std::uint32_t>(component_count - 1);
  report.dropped_area = std::accumulate(area.begin(), area.end(), 0.0) - area[largest];
  Polygons kept;
  kept.reserve(polygons.size());
  for (std::size_t f = 0; f < polygons.size(); ++f)
    if (component[f] == largest) kept.push_back(std::move(polygons[f]));
  polygons = std::move(kept);
  drop_unused_points(points, polygons);
  return {};
}

/// The wrap of a model's parts has at most this many vertices: at alpha =
/// diagonal / 40 a model's wrap has a few thousand (docs/mesh-input.md).
constexpr std::size_t max_wrap_vertices = 200'000;

/// The loaded mesh measured, within options.max_vertices, and not empty.
Expected<LoadedMesh> checked_size(LoadedMesh&& loaded, const ReadOptions& options) {
  MeshReport& report = loaded.report;
  measure(loaded.mesh, report);
  if (report.vertices > options.max_vertices)
    return make_error(ErrorCode::mesh_too_large, std::to_string(report.vertices) + " vertices after repair, over the limit of " +
                                                     std::to_string(options.max_vertices));
  if (report.faces < 4)
    return make_error(ErrorCode::too_few_faces, std::to_string(report.faces) +
                                                    " triangles after repair; a closed surface needs at least 4");
  if (!(report.area > 0.0)) return make_error(ErrorCode::zero_area, "the surface has zero area");
  return std::move(loaded);
}

Expected<LoadedMesh> repaired_mesh(detail::PolygonSoup&& soup, std::uint64_t input_bytes, const ReadOptions& options) {
  LoadedMesh loaded;
  MeshReport& report = loaded.report;
  report.format = soup.format;
  report.binary = soup.binary;
  report.input_bytes = input_bytes;
  report.input_vertices = soup.points.size();
  report.input_faces = soup.polygons.size() + soup.short_polygons_dropped;
  report.degenerate_faces_removed = soup.short_polygons_dropped;
  report.warnings = std::move(soup.warnings);

  auto checked = checked_points(soup);
  if (!checked) return std::unexpected(checked.error());
  Points points = std::move(*checked);
  soup.points = {};
  Polygons polygons = std::move(soup.polygons);
  if (polygons.empty())
    return make_error(ErrorCode::too_few_faces, "the file holds no faces (" + std::to_string(points.size()) + " vertices)");

  if (auto ok = triangulated_soup(points, polygons, report, options); !ok) return std::unexpected(ok.error());
  if (auto ok = check_budget(options.budget, "triangulating"); !ok) return std::unexpected(ok.error());
  // Wrapped rather than repaired: several parts, or faces no orientation
  // makes a manifold (docs/mesh-input.md).
  bool may_wrap = options.wrap_parts && options.keep_largest_component && !options.keep_parts;
  const bool simplifying = options.simplify_above > 0 && points.size() > options.simplify_above;
  // A query's simplification can leave a few non-manifold edges in a surface
  // that was one oriented manifold as sent: that surface is repaired as
  // before, not wrapped (a 57,600-vertex torus was wrapped to 1,059 vertices
  // in 1.25 s, past the query budget).
  const std::size_t unsimplified = points.size();
  const bool sent_manifold = may_wrap && simplifying && is_oriented_manifold(points.size(), polygons);
  // A fan is refused before anything costly (the simplification of a fan is
  // quadratic in its size too); an oriented manifold has none.
  if (simplifying && !sent_manifold)
    if (const std::size_t fan = most_triangles_on_an_edge(points.size(), polygons); fan > max_triangles_on_an_edge)
      return std::unexpected(fan_error(fan));
  if (auto ok = simplified_soup(points, polygons, report, options, may_wrap); !ok) return std::unexpected(ok.error());
  if (sent_manifold && points.size() < unsimplified) may_wrap = false;

  // Most files are oriented manifolds already: two triangles an edge at most.
  const bool oriented_manifold = is_oriented_manifold(points.size(), polygons);
  const std::size_t fan = oriented_manifold ? 2 : most_triangles_on_an_edge(points.size(), polygons);
  if (fan > max_triangles_on_an_edge) return std::unexpected(fan_error(fan));
  bool manifold = true;
  if (may_wrap && fan > 2) {
    // Wrapped as it is: orienting could only fail, at a cost quadratic in a
    // fan's size.
    manifold = false;
  } else if (!oriented_manifold) {
    const auto oriented = oriented_soup(points, polygons, report, may_wrap);
    if (!oriented) return std::unexpected(oriented.error());
    manifold = *oriented;
  }
  if (auto ok = check_budget(options.budget, "orienting the faces"); !ok) return std::unexpected(ok.error());
  const auto [component, parts] = triangle_components(points.size(), polygons);
  if (may_wrap && (parts > 1 || !manifold)) {
    auto wrap = detail::wrapped_triangles(points, polygons, options.budget, max_wrap_vertices);
    if (!wrap) return std::unexpected(wrap.error());
    loaded.mesh = std::move(wrap->mesh);
    report.wrapped_parts = static_cast<std::uint32_t>(parts);
    report.wrap_alpha = wrap->alpha;
    report.wrap_offset = wrap->offset;
    report.components_dropped = wrap->shells - 1;
    report.dropped_area = wrap->dropped_area;
    return checked_size(std::move(loaded), options);
  }

  if (auto ok = largest_component_only(points, polygons, report, options, component, parts); !ok)
    return std::unexpected(ok.error());
  PMP::polygon_soup_to_polygon_mesh(points, polygons, loaded.mesh);
  Mesh& mesh = loaded.mesh;
  if (!oriented_manifold) report.non_manifold_vertices_split += PMP::duplicate_non_manifold_vertices(mesh);
  if (CGAL::is_closed(mesh) && !PMP::is_outward_oriented(mesh)) {
    PMP::reverse_face_orientations(mesh);
    report.reoriented = true;
  }
  return checked_size(std::move(loaded), options);
}

}  // namespace

Expected<LoadedMesh> read_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                               const ReadOptions& options) {
  if (bytes.empty()) return make_error(ErrorCode::empty_input, "the input is empty");
  if (bytes.size() > options.max_bytes)
    return make_error(ErrorCode::input_too_large, std::to_string(bytes.size()) + " bytes, over the limit of " +
                                                      std::to_string(options.max_bytes));
  try {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto soup = detail::polygon_soup(text, format, options);
    if (!soup) return std::unexpected(soup.error());
    if (auto ok = check_budget(options.budget, "parsing"); !ok) return std::unexpected(ok.error());
    return repaired_mesh(std::move(*soup), bytes.size(), options);
  } catch (const CGAL::Failure_exception& e) {
    return make_error(ErrorCode::unrepairable_mesh, std::string("CGAL could not repair the mesh: ") + e.what());
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::mesh_too_large, "out of memory while reading the mesh");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("reading the mesh failed: ") + e.what());
  } catch (...) {
    return make_error(ErrorCode::internal_error, "reading the mesh failed with an unknown exception");
  }
}

Expected<LoadedMesh> read_mesh_file(const std::filesystem::path& path, const ReadOptions& options) {
  auto bytes = read_file(path, options.max_bytes);
  if (!bytes) return std::unexpected(bytes.error());
  return read_mesh(std::as_bytes(std::span(bytes->data(), bytes->size())),
                   mesh_format_from_name(path.extension().string()), options);
}

}  // namespace topomatch
