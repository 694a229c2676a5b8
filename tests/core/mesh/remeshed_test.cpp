#include "topomatch/mesh/remeshed.hpp"

#include "topomatch/mesh/mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace topomatch;

namespace {

Mesh generated(ShapeKind kind, std::size_t vertices) {
  ShapeOptions o;
  o.kind = kind;
  o.target_vertices = vertices;
  auto s = generate_shape(o);
  REQUIRE(s);
  return std::move(s->mesh);
}

struct Topology {
  long euler = 0;
  std::size_t border_halfedges = 0;
};

Topology topology(const Mesh& m) {
  Topology t;
  t.euler = static_cast<long>(m.number_of_vertices()) - static_cast<long>(m.number_of_edges()) +
            static_cast<long>(m.number_of_faces());
  for (auto h : m.halfedges())
    if (m.is_border(h)) ++t.border_halfedges;
  return t;
}

double radius_spread(const Mesh& m) {
  double lo = 1e300, hi = 0.0;
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y() + p.z() * p.z());
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return hi / lo;
}

}  // namespace

TEST_CASE("remeshed: a new tessellation of the same closed surface", "[core][remeshed]") {
  const Mesh sphere = generated(ShapeKind::sphere, 2000);
  auto r = remeshed(sphere, 1.0);
  REQUIRE(r);
  // About as many vertices at factor 1, twice the edge gives about a quarter.
  CHECK(r->number_of_vertices() > sphere.number_of_vertices() / 2);
  CHECK(r->number_of_vertices() < sphere.number_of_vertices() * 2);
  auto coarse = remeshed(sphere, 2.0);
  REQUIRE(coarse);
  CHECK(coarse->number_of_vertices() < r->number_of_vertices() / 2);
  // Still a closed genus-0 surface lying on the sphere.
  CHECK(topology(*r).border_halfedges == 0);
  CHECK(topology(*r).euler == 2);
  CHECK(radius_spread(*r) < 1.02 * radius_spread(sphere) + 0.01);
}

TEST_CASE("remeshed keeps a torus a torus", "[core][remeshed]") {
  auto r = remeshed(generated(ShapeKind::torus, 3000), 1.0);
  REQUIRE(r);
  CHECK(topology(*r).border_halfedges == 0);
  CHECK(topology(*r).euler == 0);
}

TEST_CASE("remeshed refuses a factor outside [0.25, 4]", "[core][remeshed]") {
  const Mesh sphere = generated(ShapeKind::sphere, 500);
  for (double f : {0.0, 0.1, 5.0, std::nan("")}) {
    auto r = remeshed(sphere, f);
    REQUIRE_FALSE(r);
    CHECK(r.error().code == ErrorCode::bad_parameter);
  }
}
