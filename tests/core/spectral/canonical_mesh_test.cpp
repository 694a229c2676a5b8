#include "topomatch/spectral/canonical_mesh.hpp"

#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/transformed.hpp"

#include "generated_meshes.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace topomatch;

namespace {

Mesh posed_creature(int pose) { return testing::generated_creature(5, 1, pose, 4000); }

double canonical_area(const CanonicalMesh& c) {
  double total = 0;
  for (const auto& t : c.triangles) {
    const auto& a = c.positions[t[0]];
    const auto& b = c.positions[t[1]];
    const auto& d = c.positions[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    total += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return total;
}

}  // namespace

TEST_CASE("canonical_mesh: unit area, centred, principal axes in order", "[core][canonical_mesh]") {
  const auto c = canonical_mesh(posed_creature(1));
  REQUIRE(c);
  CHECK(c->positions.size() == c->source.size());
  CHECK(canonical_area(*c) == Approx(1.0).epsilon(1e-5));
  double centre[3] = {0, 0, 0}, spread[3] = {0, 0, 0};
  for (const auto& p : c->positions)
    for (int k = 0; k < 3; ++k) centre[k] += p[k] / static_cast<double>(c->positions.size()), spread[k] += p[k] * p[k];
  for (int k = 0; k < 3; ++k) CHECK(std::abs(centre[k]) < 0.05);  // the area centroid, not the vertex mean
  CHECK(spread[0] >= spread[1]);
  CHECK(spread[1] >= spread[2]);
}

TEST_CASE("canonical_mesh: a moved, rotated or scaled copy simplifies to the same mesh", "[core][canonical_mesh]") {
  const Mesh m = posed_creature(2);
  const auto a = canonical_mesh(m, 1500);
  REQUIRE(a);
  CHECK(a->positions.size() <= 1500);
  CHECK(a->positions.size() >= 1350);
  Mesh moved = transformed(m, rotation_matrix(1, 0.9));
  moved = transformed(moved, rotation_matrix(0, -0.4));
  moved = transformed(moved, scaling_matrix(2.5, 2.5, 2.5));
  for (const auto v : moved.vertices()) moved.point(v) = moved.point(v) + Vector3(3, -1, 7);
  const auto b = canonical_mesh(moved, 1500);
  REQUIRE(b);
  REQUIRE(a->triangles == b->triangles);
  REQUIRE(a->source == b->source);
  double worst = 0;
  for (std::size_t v = 0; v < a->positions.size(); ++v)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a->positions[v][k] - b->positions[v][k]));
  CHECK(worst < 1e-6);
  // Without simplification every vertex is kept.
  const auto whole = canonical_mesh(m);
  REQUIRE(whole);
  CHECK(whole->positions.size() == m.number_of_vertices());
  CHECK(whole->triangles.size() == m.number_of_faces());
}

TEST_CASE("affine_normalised: whitened volume moments, at most the vertices asked for, none for a flat sheet",
          "[core][canonical_mesh]") {
  const auto c = canonical_mesh(posed_creature(1), 2000);
  REQUIRE(c);
  const auto a = affine_normalised(*c, 600);
  REQUIRE(a);
  CHECK(a->positions.size() <= 600);
  CHECK(a->positions.size() >= 540);
  for (const std::uint32_t v : a->source) CHECK(v < c->positions.size());
  // The volume's centroid at the origin and its second moments the identity,
  // up to what the simplification to 600 vertices moves.
  double volume = 0.0, first[3] = {0, 0, 0}, second[3][3] = {};
  for (const auto& t : a->triangles) {
    const auto &p = a->positions[t[0]], &q = a->positions[t[1]], &r = a->positions[t[2]];
    const double v = (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) +
                      p[2] * (q[0] * r[1] - q[1] * r[0])) / 6.0;
    volume += v;
    for (int i = 0; i < 3; ++i) {
      const double s_i = p[i] + q[i] + r[i];
      first[i] += v * s_i / 4.0;
      for (int j = 0; j < 3; ++j)
        second[i][j] += v / 20.0 * (p[i] * p[j] + q[i] * q[j] + r[i] * r[j] + s_i * (p[j] + q[j] + r[j]));
    }
  }
  volume = std::fabs(volume);
  REQUIRE(volume > 0.0);
  for (int i = 0; i < 3; ++i) {
    CHECK(std::fabs(first[i] / volume) < 0.05);
    for (int j = 0; j < 3; ++j) CHECK(std::fabs(second[i][j] / volume - (i == j ? 1.0 : 0.0)) < 0.05);
  }

  // A flat square of two triangles encloses no volume: no affine copy.
  CanonicalMesh sheet;
  sheet.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 3}};
  sheet.source = {0, 1, 2, 3};
  CHECK_FALSE(affine_normalised(sheet, 600));
}
