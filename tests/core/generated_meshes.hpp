// topomatch's own generated creatures as meshes, for the core tests that need
// a posed, many-limbed model rather than a shape built vertex by vertex
// (test_meshes.hpp).
#pragma once

#include "topomatch/mesh/mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <utility>

namespace topomatch::testing {

/// The creature `topomatch generate --limbs L --species S --pose P --vertices V` writes.
inline Mesh generated_creature(int limbs, int species, int pose, std::size_t vertices) {
  ShapeOptions o;
  o.limbs = limbs;
  o.species = species;
  o.pose = pose;
  o.target_vertices = vertices;
  auto shape = generate_shape(o);
  REQUIRE(shape);
  return std::move(shape->mesh);
}

}  // namespace topomatch::testing
