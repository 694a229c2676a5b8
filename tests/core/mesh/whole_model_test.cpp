// Models that are not one closed manifold: several parts, edges shared by
// more than two faces, coarse meshes (docs/mesh-input.md, "Models of several
// parts"). Each is described whole: wrapped, refined, or both.
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/mesh/read_mesh.hpp"
#include "topomatch/shapes/write_generated_shape.hpp"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/boost/graph/helpers.h>

#include <catch2/catch.hpp>

#include "read_text.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

using namespace topomatch;
using topomatch::testing::read_text;

namespace {

/// A triangle soup as OFF text.
struct Soup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::size_t, 3>> triangles;

  std::string off() const {
    std::ostringstream out;
    out.precision(17);
    out << "OFF\n" << points.size() << ' ' << triangles.size() << " 0\n";
    for (const auto& p : points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    for (const auto& t : triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    return out.str();
  }
  /// An axis-aligned box from `lo` to `hi`, outward oriented, as a new part.
  void add_box(std::array<double, 3> lo, std::array<double, 3> hi) {
    const std::size_t b = points.size();
    for (int i = 0; i < 8; ++i)
      points.push_back({i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
    const std::size_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
      triangles.push_back({b + f[0], b + f[1], b + f[2]});
      triangles.push_back({b + f[0], b + f[2], b + f[3]});
    }
  }
};

Soup soup_of_off(const std::string& text) {
  std::istringstream in(text);
  std::string magic;
  std::size_t v = 0, f = 0, e = 0;
  in >> magic >> v >> f >> e;
  Soup s;
  s.points.resize(v);
  for (auto& p : s.points) in >> p[0] >> p[1] >> p[2];
  for (std::size_t i = 0; i < f; ++i) {
    std::size_t n = 0, a = 0, b = 0, c = 0;
    in >> n >> a >> b >> c;
    s.triangles.push_back({a, b, c});
  }
  return s;
}

/// The soup cut in two at the plane x = `cut`: each face goes to the side of
/// its centroid, the vertices the two sides share are duplicated, and the
/// second side moves by `gap` along x, so that the parts do not touch.
Soup split_in_two(const Soup& s, double cut, double gap) {
  Soup out;
  std::vector<std::array<std::size_t, 2>> copy(s.points.size(), {SIZE_MAX, SIZE_MAX});
  for (const auto& t : s.triangles) {
    const double cx = (s.points[t[0]][0] + s.points[t[1]][0] + s.points[t[2]][0]) / 3.0;
    const std::size_t side = cx < cut ? 0 : 1;
    std::array<std::size_t, 3> nt{};
    for (int k = 0; k < 3; ++k) {
      std::size_t& c = copy[t[k]][side];
      if (c == SIZE_MAX) {
        c = out.points.size();
        auto p = s.points[t[k]];
        if (side == 1) p[0] += gap;
        out.points.push_back(p);
      }
      nt[k] = c;
    }
    out.triangles.push_back(nt);
  }
  return out;
}

std::size_t shells(const Mesh& mesh) {
  Mesh copy = mesh;
  auto fcc = copy.add_property_map<Mesh::Face_index, std::size_t>("f:cc").first;
  return CGAL::Polygon_mesh_processing::connected_components(copy, fcc);
}

void check_watertight(const LoadedMesh& m) {
  CHECK(CGAL::is_valid_polygon_mesh(m.mesh));
  CHECK(CGAL::is_closed(m.mesh));
  CHECK(CGAL::is_triangle_mesh(m.mesh));
  CHECK(shells(m.mesh) == 1);
  CHECK(CGAL::Polygon_mesh_processing::is_outward_oriented(m.mesh));
  CHECK(m.report.boundary_loops == 0);
}

}  // namespace

TEST_CASE("several parts: one closed manifold wrap of all of them", "[core][read_mesh][wrap]") {
  // A table: a top and four legs, touching boxes, five parts.
  Soup table;
  table.add_box({0, 0, 0.9}, {2, 1, 1});
  for (const double x : {0.05, 1.85})
    for (const double y : {0.05, 0.85}) table.add_box({x, y, 0}, {x + 0.1, y + 0.1, 0.9});
  const auto wrapped = read_text(table.off());
  REQUIRE(wrapped);
  INFO(wrapped->report.vertices);
  CHECK(wrapped->report.wrapped_parts == 5);
  CHECK(wrapped->report.components_dropped == 0);
  const double diagonal = std::sqrt(4.0 + 1.0 + 1.0);
  CHECK(wrapped->report.wrap_alpha == Approx(diagonal / 40.0));
  CHECK(wrapped->report.wrap_offset == Approx(diagonal / 160.0));
  check_watertight(*wrapped);
  // The wrap holds the legs: it reaches the floor and the table's far corner.
  CHECK(wrapped->report.bbox_min[2] < 0.0);
  CHECK(wrapped->report.bbox_max[0] > 2.0);

  // Asked not to wrap, the reader keeps the top alone, as before.
  ReadOptions largest;
  largest.wrap_parts = false;
  const auto top = read_text(table.off(), std::nullopt, largest);
  REQUIRE(top);
  CHECK(top->report.wrapped_parts == 0);
  CHECK(top->report.components_dropped == 4);
  CHECK(top->report.bbox_min[2] == Approx(0.9));
  // The display copy keeps every part as it is.
  ReadOptions all;
  all.keep_parts = true;
  const auto display = read_text(table.off(), std::nullopt, all);
  REQUIRE(display);
  CHECK(display->report.vertices == 40);
  CHECK(shells(display->mesh) == 5);
}

TEST_CASE("a query's simplification leaves a soup of many parts whole for the wrap", "[core][read_mesh][wrap]") {
  // 200 small boxes on a 10 x 20 grid, 1,600 vertices: over a query limit of
  // 400, which edge collapse would reach by shrinking boxes to nothing.
  Soup boxes;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 20; ++j)
      boxes.add_box({1.0 * i, 1.0 * j, 0.0}, {1.0 * i + 0.4, 1.0 * j + 0.4, 0.4});
  ReadOptions query;
  query.simplify_above = 400;
  const auto wrapped = read_text(boxes.off(), std::nullopt, query);
  REQUIRE(wrapped);
  CHECK(wrapped->report.wrapped_parts == 200);
  check_watertight(*wrapped);
  // The wrap reaches the grid's far corners: no box was lost.
  CHECK(wrapped->report.bbox_min[0] < 0.0);
  CHECK(wrapped->report.bbox_min[1] < 0.0);
  CHECK(wrapped->report.bbox_max[0] > 9.4);
  CHECK(wrapped->report.bbox_max[1] > 19.4);
}

TEST_CASE("a non-manifold fan and a soup with parts far apart are wrapped", "[core][read_mesh][wrap]") {
  // Three fins on one edge (a non-manifold edge), closed off by nothing.
  Soup fan;
  fan.points = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5}, {-0.5, 0.8, 0.5}, {-0.5, -0.8, 0.5}};
  fan.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const auto fins = read_text(fan.off());
  REQUIRE(fins);
  CHECK(fins->report.wrapped_parts >= 1);
  check_watertight(*fins);

  // Two boxes further apart than alpha: two shells, the larger kept.
  Soup apart;
  apart.add_box({0, 0, 0}, {1, 1, 1});
  apart.add_box({5, 0, 0}, {5.5, 0.5, 0.5});
  const auto big = read_text(apart.off());
  REQUIRE(big);
  CHECK(big->report.wrapped_parts == 2);
  CHECK(big->report.components_dropped == 1);
  CHECK(big->report.dropped_area > 0.0);
  check_watertight(*big);
  CHECK(big->report.bbox_max[0] < 2.0);
}

TEST_CASE("a fan of many triangles on one edge is refused at once, not wrapped for minutes", "[core][read_mesh][wrap]") {
  Soup fan;
  fan.points = {{0, 0, 0}, {0, 0, 1}};
  const int blades = 5000;
  for (int i = 0; i < blades; ++i) {
    const double a = 6.283185307179586 * i / blades;
    fan.points.push_back({std::cos(a), std::sin(a), 0.5});
    fan.triangles.push_back({0, 1, static_cast<std::size_t>(i + 2)});
  }
  const auto refused = read_text(fan.off());
  REQUIRE_FALSE(refused);
  CHECK(refused.error().code == ErrorCode::unrepairable_mesh);
  CHECK(refused.error().message.find("5000 triangles share one edge") != std::string::npos);
}

TEST_CASE("one closed manifold is read as before, not wrapped", "[core][read_mesh][wrap]") {
  Soup box;
  box.add_box({0, 0, 0}, {1, 2, 3});
  const auto read = read_text(box.off());
  REQUIRE(read);
  CHECK(read->report.wrapped_parts == 0);
  CHECK(read->report.vertices == 8);
  CHECK(read->report.wrap_alpha == 0.0);
}

TEST_CASE("a 12-triangle box is refined, so that every method describes it", "[core][analyze][refine]") {
  Soup box;
  box.add_box({0, 0, 0}, {1, 2, 3});
  const std::string off = box.off();
  const auto a = analyze(std::as_bytes(std::span(off.data(), off.size())), MeshFormat::off);
  REQUIRE(a);
  CHECK(a->report.refined_from == 8);
  CHECK(a->report.vertices >= 1000);
  CHECK(a->report.vertices < 2600);
  CHECK(a->report.area == Approx(2 * (2 + 3 + 6)));  // the same surface, subdivided
  REQUIRE(a->spectral);
  CHECK(a->spectral->eigenvalues.size() == default_eigenpairs);
  REQUIRE(a->shapedna);
  REQUIRE(a->d2);
  CHECK(a->topo.points.size() >= 2);

  AnalyzeOptions unrefined;
  unrefined.refine_below = 0;
  const auto coarse = analyze(std::as_bytes(std::span(off.data(), off.size())), MeshFormat::off, unrefined);
  CHECK_FALSE(coarse);  // 8 vertices: too small for the spectral method
}

TEST_CASE("a model and its copy split into two parts rank each other first", "[core][analyze][wrap]") {
  topomatch::testing::TempDir dir;
  std::vector<std::string> files;
  const auto add = [&](ShapeOptions o, const std::string& name) {
    REQUIRE(write_generated_shape(o, dir / name));
    files.push_back(topomatch::testing::read_file(dir / name));
  };
  ShapeOptions o;
  o.target_vertices = 3000;
  o.kind = ShapeKind::creature;
  for (const int limbs : {2, 4, 6}) {
    o.limbs = limbs;
    add(o, "creature" + std::to_string(limbs) + ".off");
  }
  o.kind = ShapeKind::torus;
  add(o, "torus.off");
  // The four-limbed creature cut at its middle, the halves 0.2% of its size apart.
  const Soup whole = soup_of_off(files[1]);
  double lo = 1e300, hi = -1e300;
  for (const auto& p : whole.points) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
  files.push_back(split_in_two(whole, 0.5 * (lo + hi), 0.002 * (hi - lo)).off());

  std::vector<SpectralSignature> signatures;
  for (const std::string& text : files) {
    const auto a = analyze(std::as_bytes(std::span(text.data(), text.size())), MeshFormat::off);
    REQUIRE(a);
    signatures.push_back(spectral_signature(*a->spectral, a->topo));
  }
  const auto split = analyze(std::as_bytes(std::span(files[4].data(), files[4].size())), MeshFormat::off);
  REQUIRE(split);
  CHECK(split->report.wrapped_parts == 2);
  const auto original = analyze(std::as_bytes(std::span(files[1].data(), files[1].size())), MeshFormat::off);
  REQUIRE(original);
  CHECK(original->report.wrapped_parts == 0);

  RankOptions plain;
  plain.k = 0;
  plain.expand = false;
  // Each ranked against the others (itself left out).
  const auto nearest_of = [&](std::size_t q) {
    std::vector<SpectralSignature> others;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < signatures.size(); ++i)
      if (i != q) others.push_back(signatures[i]), index.push_back(i);
    return index[rank_spectral(signatures[q], others, plain).front().index];
  };
  CHECK(nearest_of(4) == 1);
  CHECK(nearest_of(1) == 4);
}
