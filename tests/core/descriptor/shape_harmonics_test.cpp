#include "topomatch/descriptor/shape_harmonics.hpp"

#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/transformed.hpp"

#include "generated_meshes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace topomatch;

namespace {

Mesh solid_creature(int limbs, int species, int pose) { return testing::generated_creature(limbs, species, pose, 3000); }

}  // namespace

TEST_CASE("shape_harmonics: one non-negative norm per shell and degree", "[core][shape_harmonics]") {
  const auto h = shape_harmonics(solid_creature(4, 0, 1));
  REQUIRE(h.size() == shape_harmonic_floats);
  for (const float x : h) {
    CHECK(std::isfinite(x));
    CHECK(x >= 0.0f);
  }
  CHECK(shape_harmonics(Mesh{}).empty());
}

TEST_CASE("shape_harmonics: the same up to the grid for a rotated, mirrored, moved and scaled copy, "
          "another creature and another pose are farther",
          "[core][shape_harmonics]") {
  const Mesh m = solid_creature(4, 0, 1);
  const auto a = shape_harmonics(m);
  const Mesh moved = testing::turned_mirrored_moved(m);
  const double copy = shape_distance(a, shape_harmonics(moved));
  const double pose = shape_distance(a, shape_harmonics(solid_creature(4, 0, 9)));
  const double other = shape_distance(a, shape_harmonics(solid_creature(6, 3, 1)));
  INFO("copy " << copy << ", another pose " << pose << ", another creature " << other);
  // The grid's sampling moves a turned copy by about a quarter of what a
  // change of pose does (1.0 against 3.7 and 8.9 here).
  CHECK(copy < 0.4 * pose);
  CHECK(copy < 0.2 * other);
}
