#include "topomatch/geodesic_distance.hpp"
#include "topomatch/read_mesh.hpp"
#include "topomatch/shapes.hpp"
#include "topomatch/topological_points.hpp"

#include "descriptor_test_meshes.hpp"
#include "test_support.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <thread>

using namespace topomatch;
using topomatch::testing::icosphere;

namespace {

struct RelativeError {
  double mean = 0.0;
  double max = 0.0;
};

/// Relative error of `d` against `truth`, over vertices farther than
/// `min_truth` from the source (close to it both are dominated by the
/// discretisation of the first ring, and the ratio blows up).
RelativeError relative_error(std::span<const double> d, std::span<const double> truth, double min_truth) {
  RelativeError e;
  std::size_t n = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    if (truth[v] < min_truth) continue;
    const double r = std::abs(d[v] - truth[v]) / truth[v];
    e.mean += r;
    e.max = std::max(e.max, r);
    ++n;
  }
  REQUIRE(n > 0);
  e.mean /= static_cast<double>(n);
  return e;
}

std::vector<double> great_circle(const Mesh& m, VertexIndex s) {
  std::vector<double> d;
  const Vector3 a = m.point(s) - CGAL::ORIGIN;
  for (VertexIndex v : m.vertices()) {
    const Vector3 b = m.point(v) - CGAL::ORIGIN;
    d.push_back(std::acos(std::clamp(a * b, -1.0, 1.0)));
  }
  return d;
}

HeatDistance heat_or_fail(const Mesh& m, const HeatOptions& options = {}) {
  auto h = heat_distance(m, options);
  if (!h) FAIL(to_string(h.error().code) << ": " << h.error().message);
  return std::move(*h);
}

void check_valid_field(std::span<const double> d, std::uint32_t source) {
  CHECK(d[source] == 0.0);
  CHECK(std::none_of(d.begin(), d.end(), [](double x) { return std::isnan(x) || x < 0.0; }));
}

}  // namespace

TEST_CASE("heat: closer to the great-circle distance on the unit sphere than Dijkstra", "[core][heat_distance]") {
  const Mesh m = icosphere(4);  // 2562 vertices
  const MeshGraph g = mesh_graph(m);
  const DijkstraDistance dijkstra(g);
  const HeatDistance heat = heat_or_fail(m);
  const HeatDistance heat_direct = heat_or_fail(m, {.intrinsic_delaunay = false});
  REQUIRE(heat.vertex_count() == g.vertex_count());

  RelativeError e_dijkstra, e_heat, e_direct;
  const std::vector<std::uint32_t> sources = {0, 17, 400, 1500, 2561};
  for (std::uint32_t s : sources) {
    const auto truth = great_circle(m, VertexIndex(s));
    const auto dd = dijkstra.distances(s), dh = heat.distances(s), dx = heat_direct.distances(s);
    check_valid_field(dh, s);
    check_valid_field(dx, s);
    for (auto [sum, d] : {std::pair{&e_dijkstra, &dd}, std::pair{&e_heat, &dh}, std::pair{&e_direct, &dx}}) {
      const RelativeError e = relative_error(*d, truth, 0.2);
      sum->mean += e.mean / static_cast<double>(sources.size());
      sum->max = std::max(sum->max, e.max);
    }
  }
  std::ostringstream report;
  report << "unit sphere, 2562 vertices, relative error beyond 0.2 rad (mean / max): Dijkstra " << e_dijkstra.mean << " / "
         << e_dijkstra.max << ", heat (intrinsic Delaunay) " << e_heat.mean << " / " << e_heat.max << ", heat (direct) "
         << e_direct.mean << " / " << e_direct.max;
  WARN(report.str());
  CHECK(e_heat.mean < 0.5 * e_dijkstra.mean);
  CHECK(e_heat.max < e_dijkstra.max);
  CHECK(e_heat.mean < 0.02);
  CHECK(e_direct.mean < 0.02);

  // The true field from a point has two critical points, the source and its
  // antipode: the plain LSD sweep counts what each approximation adds.
  std::size_t lsd_dijkstra = 0, lsd_heat = 0;
  for (std::uint32_t s : sources) {
    lsd_dijkstra += plain_lsd_points(g, dijkstra.distances(s)).size();
    lsd_heat += plain_lsd_points(g, heat.distances(s)).size();
  }
  WARN("plain LSD critical points over " << sources.size() << " fields (exact: " << 2 * sources.size() << "): Dijkstra "
                                         << lsd_dijkstra << ", heat " << lsd_heat);
  CHECK(lsd_heat == 2 * sources.size());
  CHECK(lsd_dijkstra >= 2 * sources.size());
}

TEST_CASE("heat: zero at the source, non-negative, nearly symmetric on a creature", "[core][heat_distance]") {
  auto shape = generate_shape({.kind = ShapeKind::creature, .limbs = 4, .species = 1, .pose = 2, .target_vertices = 3000});
  REQUIRE(shape.has_value());
  const Mesh& m = shape->mesh;
  const HeatDistance heat = heat_or_fail(m);
  const MeshGraph g = mesh_graph(m);
  const DijkstraDistance dijkstra(g);
  std::vector<std::uint32_t> sources;
  for (const auto& tip : shape->truth.tips) sources.push_back(tip.vertex);
  REQUIRE(sources.size() >= 3);
  std::vector<std::vector<double>> fields;
  for (std::uint32_t s : sources) {
    fields.push_back(heat.distances(s));
    check_valid_field(fields.back(), s);
    CHECK(std::all_of(fields.back().begin(), fields.back().end(), [](double x) { return x < unreachable; }));
  }
  for (std::size_t i = 0; i < sources.size(); ++i) {
    for (std::size_t j = i + 1; j < sources.size(); ++j) {
      const double a = fields[i][sources[j]], b = fields[j][sources[i]];
      INFO("tips " << i << " and " << j);
      CHECK(a == Approx(b).epsilon(0.03));
      // A geodesic is never longer than an edge path between the same ends.
      CHECK(a <= dijkstra.distances(sources[i])[sources[j]] * 1.01);
    }
  }
}

TEST_CASE("heat: two threads give the same fields as one", "[core][heat_distance]") {
  const Mesh m = topomatch::testing::torus(2.0, 0.7, 60, 30);
  for (unsigned instances : {1u, 2u}) {
    const HeatDistance heat = heat_or_fail(m, {.instances = instances});
    const std::vector<std::uint32_t> sources = {0, 101, 555, 900, 1234, 1799};
    std::vector<std::vector<double>> alone;
    for (std::uint32_t s : sources) alone.push_back(heat.distances(s));
    std::vector<std::vector<double>> together(sources.size());
    {
      std::jthread a([&] {
        for (std::size_t i = 0; i < sources.size(); i += 2) together[i] = heat.distances(sources[i]);
      });
      std::jthread b([&] {
        for (std::size_t i = 1; i < sources.size(); i += 2) together[i] = heat.distances(sources[i]);
      });
    }
    INFO(instances << " instance(s)");
    for (std::size_t i = 0; i < sources.size(); ++i) CHECK(together[i] == alone[i]);
  }
}

TEST_CASE("heat: vertex numbering matches mesh_graph, isolated vertices and other components unreachable", "[core][heat_distance]") {
  const Mesh sphere = icosphere(2);
  // The same sphere behind an isolated vertex (index 0), with a second
  // sphere after it: indices shift by one and nothing crosses components.
  Mesh m;
  const auto lone = m.add_vertex(Point3(9, 9, 9));
  for (int copy = 0; copy < 2; ++copy) {
    std::vector<VertexIndex> map;
    for (VertexIndex v : sphere.vertices()) map.push_back(m.add_vertex(sphere.point(v) + Vector3(4.0 * copy, 0, 0)));
    for (FaceIndex f : sphere.faces()) {
      std::vector<VertexIndex> corners;
      for (VertexIndex v : CGAL::vertices_around_face(sphere.halfedge(f), sphere)) corners.push_back(map[v.idx()]);
      REQUIRE(m.add_face(corners) != Mesh::null_face());
    }
  }
  const std::size_t n = sphere.number_of_vertices();
  const HeatDistance alone = heat_or_fail(sphere);
  const HeatDistance shifted = heat_or_fail(m);
  REQUIRE(shifted.vertex_count() == 2 * n + 1);
  REQUIRE(mesh_graph(m).vertex_count() == shifted.vertex_count());

  const std::uint32_t s = 37;
  const auto a = alone.distances(s);
  const auto b = shifted.distances(s + 1);
  CHECK(b[lone.idx()] == unreachable);
  for (std::size_t v = 0; v < n; ++v) {
    INFO("vertex " << v);
    CHECK(b[v + 1] == Approx(a[v]).margin(1e-9));
    CHECK(b[v + 1 + n] == unreachable);
  }
  const auto from_lone = shifted.distances(lone.idx());
  CHECK(from_lone[lone.idx()] == 0.0);
  CHECK(std::count(from_lone.begin(), from_lone.end(), unreachable) == static_cast<std::ptrdiff_t>(2 * n));
}

TEST_CASE("heat: refusals are errors, a zero-area face is mollified by the intrinsic triangulation", "[core][heat_distance]") {
  CHECK(heat_distance(icosphere(1), {.instances = 0}).error().code == ErrorCode::bad_parameter);
  Mesh points;
  for (int i = 0; i < 4; ++i) points.add_vertex(Point3(i, 0, 0));
  CHECK(heat_distance(points).error().code == ErrorCode::descriptor_failed);

  // One vertex moved onto its neighbour: a zero-length edge, two faces of zero area.
  Mesh m = icosphere(2);
  const auto h = *m.halfedges().begin();
  const VertexIndex a = m.source(h), c = m.target(h);
  m.point(c) = m.point(a);
  CHECK(heat_distance(m, {.intrinsic_delaunay = false}).error().code == ErrorCode::descriptor_failed);
  const HeatDistance heat = heat_or_fail(m);
  const auto d = heat.distances(a.idx());
  check_valid_field(d, a.idx());
  CHECK(std::all_of(d.begin(), d.end(), [](double x) { return x < unreachable; }));
  CHECK(*std::max_element(d.begin(), d.end()) == Approx(std::numbers::pi).epsilon(0.05));
}

TEST_CASE("heat and Dijkstra against CGAL's exact geodesics on evaluation meshes", "[core][heat_distance]") {
  const auto data = topomatch::testing::shared_data_or_skip("exact geodesics on TOSCA and FAUST meshes");
  if (!data) return;
  using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
  using ExactMesh = CGAL::Surface_mesh<Epick::Point_3>;
  using Traits = CGAL::Surface_mesh_shortest_path_traits<Epick, ExactMesh>;
  RelativeError e_dijkstra, e_heat, e_direct;
  std::size_t lsd_exact = 0, lsd_dijkstra = 0, lsd_heat = 0, stuck = 0;
  int fields = 0;
  for (const char* file : {"tosca_r5k/cat0.off", "tosca_r5k/david0.off", "faust_r5k/tr_reg_000.off"}) {
    const auto loaded = read_mesh_file(*data / file);
    REQUIRE(loaded.has_value());
    const Mesh& m = loaded->mesh;
    ExactMesh em;
    for (VertexIndex v : m.vertices()) em.add_vertex(Epick::Point_3(m.point(v).x(), m.point(v).y(), m.point(v).z()));
    for (FaceIndex f : m.faces()) {
      std::vector<ExactMesh::Vertex_index> corners;
      for (VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m)) corners.emplace_back(v.idx());
      REQUIRE(em.add_face(corners) != ExactMesh::null_face());
    }
    const MeshGraph g = mesh_graph(m);
    const DijkstraDistance dijkstra(g);
    const HeatDistance heat = heat_or_fail(m);
    const HeatDistance direct = heat_or_fail(m, {.intrinsic_delaunay = false});
    const auto far = dijkstra.distances(0);
    const double scale = *std::max_element(far.begin(), far.end());
    for (std::uint32_t s : {0u, static_cast<std::uint32_t>(m.number_of_vertices() / 2)}) {
      CGAL::Surface_mesh_shortest_path<Traits> exact(em);
      exact.add_source_point(ExactMesh::Vertex_index(s));
      std::vector<double> truth;
      for (auto v : em.vertices()) truth.push_back(exact.shortest_distance_to_source_points(v).first);
      const auto dd = dijkstra.distances(s), dh = heat.distances(s), dx = direct.distances(s);
      check_valid_field(dh, s);
      lsd_exact += plain_lsd_points(g, truth).size();
      lsd_dijkstra += plain_lsd_points(g, dd).size();
      lsd_heat += plain_lsd_points(g, dh).size();
      for (std::uint32_t v = 0; v < g.vertex_count(); v += 5) {
        const auto path = shortest_path(g, dh, v);
        stuck += path.empty() || path.front() != s;
      }
      for (auto [sum, d] : {std::pair{&e_dijkstra, &dd}, std::pair{&e_heat, &dh}, std::pair{&e_direct, &dx}}) {
        const RelativeError e = relative_error(*d, truth, 0.05 * scale);
        sum->mean += e.mean;
        sum->max = std::max(sum->max, e.max);
      }
      ++fields;
    }
  }
  e_dijkstra.mean /= fields;
  e_heat.mean /= fields;
  e_direct.mean /= fields;
  std::ostringstream report;
  report << "cat0, david0, tr_reg_000, 2 sources each, relative error against exact geodesics beyond 5% of the diameter "
            "(mean / max): Dijkstra "
         << e_dijkstra.mean << " / " << e_dijkstra.max << ", heat (intrinsic Delaunay) " << e_heat.mean << " / " << e_heat.max
         << ", heat (direct) " << e_direct.mean << " / " << e_direct.max << "; plain LSD critical points: exact " << lsd_exact
         << ", Dijkstra " << lsd_dijkstra << ", heat " << lsd_heat << "; shortest_path on heat stuck " << stuck << " times";
  WARN(report.str());
  CHECK(e_heat.mean < e_dijkstra.mean);
  CHECK(e_heat.mean < 0.03);
  // Remeshed scans have obtuse triangles, where the direct cotan Laplacian
  // goes wrong: the reason intrinsic_delaunay is the default.
  CHECK(e_heat.mean < e_direct.mean);
  CHECK(stuck == 0);
}

TEST_CASE("heat: tip-to-tip distances depend less on the tessellation than Dijkstra's", "[core][heat_distance]") {
  // One creature in one pose meshed at four resolutions: the surface is the
  // same, so the spread of a tip-to-tip distance over the meshes is the
  // solver's tessellation-dependent error, which no normalization removes.
  constexpr int limbs = 5;
  std::vector<std::vector<double>> by_dijkstra, by_heat;  // [pair][mesh]
  for (std::size_t vertices : {2000u, 3000u, 4500u, 6000u}) {
    auto shape = generate_shape({.kind = ShapeKind::creature, .limbs = limbs, .species = 2, .pose = 1, .target_vertices = vertices});
    REQUIRE(shape.has_value());
    std::vector<std::uint32_t> tip(limbs);
    for (const auto& t : shape->truth.tips) {
      if (t.limb >= 0) tip[t.limb] = t.vertex;
    }
    const MeshGraph g = mesh_graph(shape->mesh);
    const DijkstraDistance dijkstra(g);
    const HeatDistance heat = heat_or_fail(shape->mesh);
    std::size_t pair = 0;
    for (int i = 0; i < limbs; ++i) {
      const auto dd = dijkstra.distances(tip[i]), dh = heat.distances(tip[i]);
      for (int j = i + 1; j < limbs; ++j, ++pair) {
        if (by_dijkstra.size() <= pair) by_dijkstra.emplace_back(), by_heat.emplace_back();
        by_dijkstra[pair].push_back(dd[tip[j]]);
        by_heat[pair].push_back(dh[tip[j]]);
      }
    }
  }
  auto mean_spread = [](const std::vector<std::vector<double>>& values) {
    double sum = 0.0;
    for (const auto& v : values) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      sum += (*hi - *lo) / *hi;
    }
    return sum / static_cast<double>(values.size());
  };
  const double spread_dijkstra = mean_spread(by_dijkstra), spread_heat = mean_spread(by_heat);
  WARN("tip-to-tip distance over 2k..6k-vertex meshes of one surface, mean (max - min) / max per pair: Dijkstra "
       << spread_dijkstra << ", heat " << spread_heat);
  CHECK(spread_heat < spread_dijkstra);
}

TEST_CASE("heat: shortest_path descends a heat field back to its source", "[core][heat_distance]") {
  // describe() traces the diameter path with shortest_path(), which stops at
  // a local minimum other than the source: a heat field must have none.
  auto shape = generate_shape({.kind = ShapeKind::creature, .limbs = 6, .species = 3, .pose = 4, .target_vertices = 4000});
  REQUIRE(shape.has_value());
  const MeshGraph g = mesh_graph(shape->mesh);
  const HeatDistance heat = heat_or_fail(shape->mesh);
  for (const auto& tip : shape->truth.tips) {
    const auto d = heat.distances(tip.vertex);
    std::size_t stuck = 0;
    for (std::uint32_t v = 0; v < g.vertex_count(); v += 7) {
      const auto path = shortest_path(g, d, v);
      stuck += path.empty() || path.front() != tip.vertex;
    }
    INFO("source " << tip.vertex);
    CHECK(stuck == 0);
  }
}
