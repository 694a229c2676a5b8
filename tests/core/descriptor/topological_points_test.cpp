#include "topomatch/descriptor/topological_points.hpp"

#include "topomatch/descriptor/curvature_distribution.hpp"

#include "topomatch/geodesic/diameter.hpp"
#include "topomatch/geodesic/dijkstra_distance.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include "test_meshes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace topomatch;
using topomatch::testing::icosphere;
using topomatch::testing::spiky_sphere;
using topomatch::testing::torus;

namespace {

struct Swept {
  MeshGraph graph;
  Diameter dia;
  std::vector<CriticalPoint> checked, plain;
};

Swept sweep(const Mesh& m, double min_length_fraction = 0.05, double min_area_fraction = 0.001) {
  Swept s{mesh_graph(m), {}, {}, {}};
  const DijkstraDistance solver(s.graph);
  s.dia = diameter(s.graph, solver);
  s.checked = topological_points(s.graph, s.dia.source_distances, s.dia.source,
                                 {min_length_fraction * s.dia.length, min_area_fraction * s.graph.total_area});
  s.plain = plain_lsd_points(s.graph, s.dia.source_distances);
  return s;
}

std::size_t count(const std::vector<CriticalPoint>& pts, PointKind kind) {
  std::size_t n = 0;
  for (const auto& p : pts) n += p.kind == kind;
  return n;
}

double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/// Randomly perturbs vertices radially: a "noisy sphere" like the paper's epcot.
Mesh noisy_sphere(int levels, double amplitude) {
  std::uint64_t state = 12345;
  return icosphere(levels, [&](const Point3& p) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double r = 1.0 + amplitude * ((static_cast<double>(state >> 11) / 9007199254740992.0) - 0.5);
    return Point3(p.x() * r, p.y() * r, p.z() * r);
  });
}

}  // namespace

TEST_CASE("topological_points: sphere and ellipsoid give 2 maxima, no saddle", "[core][topological_points]") {
  for (const Mesh& m : {icosphere(4), icosphere(4, [](const Point3& p) { return Point3(2 * p.x(), p.y(), 0.6 * p.z()); })}) {
    const Swept s = sweep(m);
    CHECK(count(s.checked, PointKind::maximum) == 2);
    CHECK(count(s.checked, PointKind::saddle) == 0);
  }
}

TEST_CASE("topological_points: a noisy sphere still gives 2 maxima, plain LSD does not", "[core][topological_points]") {
  const Swept s = sweep(noisy_sphere(4, 0.3));
  CHECK(count(s.checked, PointKind::maximum) == 2);
  CHECK(count(s.checked, PointKind::saddle) == 0);
  CHECK(s.plain.size() > 10);
  // The PL Euler relation holds for plain LSD: maxima - saddles = 2 on a sphere
  // (counting a k-arc saddle once; the noise makes simple saddles the rule).
  CHECK(count(s.plain, PointKind::maximum) >= count(s.plain, PointKind::saddle));
}

TEST_CASE("topological_points: a torus gives the 2 handle saddles", "[core][topological_points]") {
  const Swept s = sweep(torus(2.0, 0.6, 80, 30));
  std::size_t handles = 0;
  for (const auto& p : s.checked) handles += p.handle;
  CHECK(handles == 2);
  CHECK(count(s.checked, PointKind::saddle) == 2);
  CHECK(count(s.checked, PointKind::maximum) == 2);
}

TEST_CASE("topological_points: every spike tip gets a maximum, every other spike a saddle at its base", "[core][topological_points]") {
  const double h = 2.0;
  const std::vector<std::vector<std::array<double, 3>>> sets = {
      {{1, 0, 0}, {-1, 0, 0}},
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
  };
  for (auto dirs : sets) {
    for (auto& d : dirs) {
      const double l = std::hypot(d[0], d[1], d[2]);
      for (auto& x : d) x /= l;
    }
    const Swept s = sweep(spiky_sphere(4, dirs, h));
    const DijkstraDistance solver(s.graph);
    INFO("spikes: " << dirs.size());
    std::size_t tips_found = 0, bases_found = 0, bases_required = 0;
    for (const auto& d : dirs) {
      // The tip is the vertex farthest out along the spike's direction.
      std::uint32_t tip = 0;
      double best = -1.0;
      for (std::uint32_t v = 0; v < s.graph.vertex_count(); ++v) {
        const auto& q = s.graph.positions[v];
        const double along = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
        if (along > best) best = along, tip = v;
      }
      const auto from_tip = solver.distances(tip);
      const std::array<double, 3> base{d[0], d[1], d[2]};
      bool tip_ok = false, base_ok = false;
      for (const auto& p : s.checked) {
        if (p.kind == PointKind::maximum && from_tip[p.vertex] < 0.1 * h) tip_ok = true;
        if (p.kind == PointKind::saddle && dist(s.graph.positions[p.vertex], base) < 0.5) base_ok = true;
      }
      tips_found += tip_ok;
      // Neither the source's spike nor the last one the waterfront enters
      // (holding the global maximum) splits the front.
      const bool required = from_tip[s.dia.source] > 0.1 * h && from_tip[s.dia.target] > 0.1 * h;
      bases_required += required;
      bases_found += required && base_ok;
    }
    CHECK(tips_found == dirs.size());
    CHECK(bases_found == bases_required);
    CHECK(bases_required == dirs.size() - 2);
    CHECK(count(s.checked, PointKind::maximum) <= dirs.size() + 1);
    CHECK(count(s.checked, PointKind::saddle) <= dirs.size());
    CHECK(s.plain.size() >= s.checked.size());
  }
}

TEST_CASE("topological_points: a zero threshold keeps every split, like plain LSD's maxima", "[core][topological_points]") {
  const Swept s = sweep(noisy_sphere(3, 0.3), 0.0, 0.0);
  // With no threshold every local maximum of f is registered.
  CHECK(count(s.checked, PointKind::maximum) == count(s.plain, PointKind::maximum));
}

TEST_CASE("topological_points: apex placement moves thick limbs' maxima to their ends, and nothing else", "[core][topological_points]") {
  // Species 2 has short thick limbs: where the waterfront closes is on the
  // rim of the end cap, well away from the limb's end.
  ShapeOptions o;
  o.kind = ShapeKind::creature;
  o.limbs = 5;
  o.species = 2;
  o.pose = 3;
  o.target_vertices = 5000;
  const auto shape = generate_shape(o);
  REQUIRE(shape.has_value());
  const MeshGraph g = mesh_graph(shape->mesh);
  const DijkstraDistance solver(g);
  const Diameter dia = diameter(g, solver);
  const BranchThresholds t{0.05 * dia.length, 0.001 * g.total_area};
  const auto closure = topological_points(g, dia.source_distances, dia.source, t);
  const auto apex = apex_placed(g, dia.source_distances, dia.source, closure, angle_deficits(g));

  // The same saddles, the same number of maxima.
  auto saddles = [](const std::vector<CriticalPoint>& pts) {
    std::vector<std::uint32_t> v;
    for (const auto& p : pts)
      if (p.kind == PointKind::saddle) v.push_back(p.vertex);
    return v;
  };
  CHECK(saddles(apex) == saddles(closure));
  CHECK(count(apex, PointKind::maximum) == count(closure, PointKind::maximum));

  // Per truth tip, the nearest maximum's distance in limb lengths.
  auto errors = [&](const std::vector<CriticalPoint>& pts) {
    std::vector<double> e;
    for (const auto& tip : shape->truth.tips) {
      const auto d = solver.distances(tip.vertex);
      double best = unreachable;
      for (const auto& p : pts)
        if (p.kind == PointKind::maximum) best = std::min(best, d[p.vertex]);
      e.push_back(best / tip.limb_length);
    }
    return e;
  };
  const auto a = errors(apex), c = errors(closure);
  double sum_a = 0, sum_c = 0;
  int within_a = 0, within_c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sum_a += a[i], sum_c += c[i];
    within_a += a[i] < 0.10, within_c += c[i] < 0.10;
  }
  WARN("tips within 10% of the limb length: apex " << within_a << "/" << a.size() << ", front closure " << within_c << "/"
                                                   << c.size() << "; mean error " << sum_a / a.size() << " vs " << sum_c / c.size());
  CHECK(within_a > within_c);
  CHECK(sum_a < 0.6 * sum_c);
}

TEST_CASE("topological_points: apex placement leaves a sphere's two points alone", "[core][topological_points]") {
  const Mesh m = icosphere(4);
  const MeshGraph g = mesh_graph(m);
  const DijkstraDistance solver(g);
  const Diameter dia = diameter(g, solver);
  const BranchThresholds t{0.05 * dia.length, 0.001 * g.total_area};
  const auto closure = topological_points(g, dia.source_distances, dia.source, t);
  const auto apex = apex_placed(g, dia.source_distances, dia.source, closure, angle_deficits(g));
  REQUIRE(apex.size() == 2);
  CHECK(apex[0].vertex == closure[0].vertex);
  CHECK(apex[1].vertex == closure[1].vertex);
}
