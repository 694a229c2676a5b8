#include "topomatch/spectral/intrinsic_triangulation.hpp"

#include "topomatch/spectral/canonical_mesh.hpp"

#include "topomatch/mesh/mesh.hpp"

#include "test_meshes.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace topomatch;
using topomatch::testing::icosphere;
using topomatch::testing::with_slivers;

namespace {

/// The smallest sum of the two angles' cotangents over interior edges.
double worst_cotan_sum(const IntrinsicTriangulation& t) {
  const auto cot = [](double a, double b, double c) {
    const double s = (a + b + c) / 2, area = std::sqrt(std::max(0.0, s * (s - a) * (s - b) * (s - c)));
    return (b * b + c * c - a * a) / (4 * area);
  };
  double worst = 1e300;
  for (std::size_t h = 0; h < t.lengths.size(); ++h) {
    if (t.twin[h] < 0) continue;
    const auto o = static_cast<std::size_t>(t.twin[h]);
    const auto len = [&](std::size_t g, int k) { return t.lengths[g - g % 3 + (g % 3 + k) % 3]; };
    worst = std::min(worst, cot(t.lengths[h], len(h, 1), len(h, 2)) + cot(t.lengths[o], len(o, 1), len(o, 2)));
  }
  return worst;
}

}  // namespace

TEST_CASE("intrinsic_triangulation: flips to Delaunay, keeping area and vertices", "[core][intrinsic_triangulation]") {
  // Skewed: a sphere squashed along one axis after a twist has obtuse triangles.
  const Mesh m = icosphere(3, [](const Point3& p) { return Point3(3 * p.x() + p.y(), p.y(), 0.3 * p.z()); });
  IntrinsicOptions plain;
  plain.delaunay = false;
  const auto c = canonical_mesh(m);
  REQUIRE(c);
  const auto before = intrinsic_triangulation(*c, plain);
  const auto after = intrinsic_triangulation(*c);
  CHECK(worst_cotan_sum(before) < 0.0);
  CHECK(after.flips > 0);
  CHECK(worst_cotan_sum(after) > -1e-8);
  CHECK(after.faces.size() == m.number_of_faces());
  CHECK(after.vertex_count == m.number_of_vertices());
  CHECK(after.area() == Approx(1.0).epsilon(1e-5));  // the canonical frame has unit area
  for (std::size_t h = 0; h < after.twin.size(); ++h) {
    REQUIRE(after.twin[h] >= 0);  // closed
    CHECK(after.twin[static_cast<std::size_t>(after.twin[h])] == static_cast<std::int64_t>(h));
    CHECK(after.lengths[static_cast<std::size_t>(after.twin[h])] == after.lengths[h]);
  }
}

TEST_CASE("intrinsic_triangulation: a Delaunay mesh is left alone, scale and mollification", "[core][intrinsic_triangulation]") {
  const Mesh m = icosphere(2);
  const auto t = intrinsic_triangulation(*canonical_mesh(m));
  CHECK(t.flips == 0);
  CHECK(t.area() == Approx(1.0).epsilon(1e-5));
  // A zero-area sliver gets a positive area after mollification, and the
  // triangle inequality holds strictly everywhere.
  const auto s = intrinsic_triangulation(*canonical_mesh(with_slivers(m, 5, 0.5, 0.0)));
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const double a = s.lengths[3 * f], b = s.lengths[3 * f + 1], c = s.lengths[3 * f + 2];
    CHECK(a + b > c);
    CHECK(b + c > a);
    CHECK(c + a > b);
  }
}
