#include "topomatch/descriptor/light_field.hpp"

#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/transformed.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include "generated_meshes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

using namespace topomatch;

namespace {

Mesh silhouetted_creature(int limbs, int species, int pose) { return testing::generated_creature(limbs, species, pose, 3000); }

/// Rotation by `radians` about the unit axis `a` (Rodrigues), row-major.
Matrix3 about(const Direction& a, double radians) {
  const double c = std::cos(radians), s = std::sin(radians), t = 1.0 - c;
  return {t * a[0] * a[0] + c,        t * a[0] * a[1] - s * a[2], t * a[0] * a[2] + s * a[1],
          t * a[0] * a[1] + s * a[2], t * a[1] * a[1] + c,        t * a[1] * a[2] - s * a[0],
          t * a[0] * a[2] - s * a[1], t * a[1] * a[2] + s * a[0], t * a[2] * a[2] + c};
}

Direction turned(const Matrix3& m, const Direction& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

}  // namespace

TEST_CASE("light_field: a sphere's silhouettes are full disks, each the same, with no moment of m > 0",
          "[core][light_field]") {
  ShapeOptions o;
  o.kind = ShapeKind::sphere;
  o.target_vertices = 3000;
  auto sphere = generate_shape(o);
  REQUIRE(sphere);
  const auto f = light_field(sphere->mesh);
  REQUIRE(f.size() == light_field_floats);
  for (std::size_t view = 0; view < light_field_views; ++view) {
    const float* m = &f[view * light_field_moments];
    INFO("view " << view);
    // |A_00| is the silhouette's area over pi: the unit disk's, less the
    // pixels the polygonal outline leaves out.
    CHECK(m[0] == Approx(1.0).margin(0.03));
    // Moments are ordered (0,0), (1,1), (2,0), (2,2), (3,1), ...: those of
    // m > 0 vanish for a figure symmetric under every turn.
    for (const std::size_t j : {1u, 3u, 4u, 7u, 8u}) CHECK(m[j] < 0.02);
  }
  for (const float x : f) {
    CHECK(std::isfinite(x));
    CHECK(x >= 0.0f);
  }
  CHECK(light_field(Mesh{}).empty());
}

TEST_CASE("light_field: a turned, mirrored, moved and scaled copy is nearer than another pose, another creature "
          "farther",
          "[core][light_field]") {
  const Mesh m = silhouetted_creature(4, 0, 1);
  const auto a = light_field(m);
  const Mesh moved = testing::turned_mirrored_moved(m);
  const double copy = light_field_distance(a.data(), light_field(moved).data());
  const double pose = light_field_distance(a.data(), light_field(silhouetted_creature(4, 0, 9)).data());
  const double other = light_field_distance(a.data(), light_field(silhouetted_creature(6, 3, 1)).data());
  INFO("copy " << copy << ", another pose " << pose << ", another creature " << other);
  // The pixels move under a turn within the image (0.8 here, against 3.4 for
  // another pose and 7.9 for another creature).
  CHECK(copy < 0.25 * pose);
  CHECK(copy < 0.15 * other);
}

TEST_CASE("light_field_distance: zero between views permuted by a rotation of the cube, not by any permutation",
          "[core][light_field]") {
  std::vector<float> a(light_field_floats);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>((i * 7919) % 101) / 10.0f;
  CHECK(light_field_distance(a.data(), a.data()) == 0.0);

  // A quarter turn about the third axis and a third of a turn about a cube
  // diagonal take the directions to the directions.
  const auto& d = light_field_directions();
  const double third = std::sqrt(1.0 / 3.0);
  for (const Matrix3& turn : {rotation_matrix(2, std::numbers::pi / 2.0), about({third, third, third}, 2.0 * std::numbers::pi / 3.0)}) {
    std::vector<float> b(light_field_floats);
    for (std::size_t i = 0; i < light_field_views; ++i) {
      const Direction r = turned(turn, d[i]);
      std::size_t j = light_field_views;
      for (std::size_t k = 0; k < light_field_views; ++k)
        if (std::fabs(r[0] * d[k][0] + r[1] * d[k][1] + r[2] * d[k][2]) > 0.999) j = k;
      REQUIRE(j < light_field_views);
      std::copy_n(&a[i * light_field_moments], light_field_moments, &b[j * light_field_moments]);
    }
    CHECK(b != a);
    CHECK(light_field_distance(a.data(), b.data()) == 0.0);
    CHECK(light_field_distance(b.data(), a.data()) == 0.0);
  }

  // Swapping two axes' views and nothing else is no rotation's permutation.
  std::vector<float> swapped = a;
  std::swap_ranges(&swapped[0], &swapped[light_field_moments], &swapped[light_field_moments]);
  CHECK(light_field_distance(a.data(), swapped.data()) > 0.0);
}

TEST_CASE("shape_distance: the harmonics by L1, the light field by its rotations", "[core][light_field]") {
  std::vector<float> a(shape_term_floats, 1.0f), b = a;
  b[3] = 3.0f;  // a harmonic 2 apart
  CHECK(shape_distance(a, b) == Approx(2.0));
  b[shape_harmonic_floats + 5] = 1.5f;  // a moment of one view 0.5 apart: no rotation can hide it
  CHECK(shape_distance(a, b) == Approx(2.0 + light_field_weight * 0.5));
  CHECK(shape_distance(a, std::vector<float>(10, 1.0f)) == 0.0);  // another length: not comparable
}
