// topomatch's own generated shapes as meshes, for the tests that need a posed,
// many-limbed model (or a plain generated shape) rather than one built vertex
// by vertex (test_meshes.hpp).
#pragma once

#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/transformed.hpp"
#include "topomatch/shapes/generate_shape.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <utility>

namespace topomatch::testing {

/// What `topomatch generate --shape K --limbs L --species S --pose P --vertices V` writes
/// (limbs, species and pose matter for creatures only).
inline Mesh generated_shape(ShapeKind kind, int limbs, int species, int pose, std::size_t vertices) {
  ShapeOptions o;
  o.kind = kind;
  o.limbs = limbs;
  o.species = species;
  o.pose = pose;
  o.target_vertices = vertices;
  auto shape = generate_shape(o);
  REQUIRE(shape);
  return std::move(shape->mesh);
}

/// The creature `topomatch generate --limbs L --species S --pose P --vertices V` writes.
inline Mesh generated_creature(int limbs, int species, int pose, std::size_t vertices) {
  return generated_shape(ShapeKind::creature, limbs, species, pose, vertices);
}

/// `m` turned about two axes, mirrored, scaled by 2.5 and moved: what an
/// invariant descriptor must see as `m`.
inline Mesh turned_mirrored_moved(const Mesh& m) {
  Mesh moved = transformed(m, rotation_matrix(2, 0.7));
  moved = transformed(moved, rotation_matrix(0, 1.9));
  moved = transformed(moved, scaling_matrix(-2.5, 2.5, 2.5));
  for (const auto v : moved.vertices()) moved.point(v) = moved.point(v) + Vector3(3, -1, 7);
  return moved;
}

}  // namespace topomatch::testing
