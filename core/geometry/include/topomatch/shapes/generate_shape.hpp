// Generated closed meshes with known topology and feature points:
// test inputs and the demo collection, needing no outside data.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/shapes/shape_options.hpp"
#include "topomatch/mesh/mesh.hpp"

namespace topomatch {

struct GeneratedShape {
  Mesh mesh;
  ShapeTruth truth;
};

/// A closed, one-component mesh of the designed genus with
/// options.target_vertices vertices within 10%, and its ground truth
/// (docs/shapes.md, which gives the measured accuracy and cost).
/// Deterministic for equal options, within a process and across runs. Errors: bad_parameter (limbs outside 1..8, target_vertices outside
/// [500, 2'000'000], unknown species); internal_error when CGAL fails or the
/// mesh fails its own checks (a bug).
Expected<GeneratedShape> generate_shape(const ShapeOptions& options);

}  // namespace topomatch
