// Generated closed meshes with known topology and feature points (issue 2):
// test inputs and the demo collection, needing no outside data.
#pragma once

#include "topomatch/error.hpp"
#include "topomatch/shape_options.hpp"
#include "topomatch/mesh.hpp"

namespace topomatch {

struct GeneratedShape {
  Mesh mesh;
  ShapeTruth truth;
};

/// Deterministic for equal options. Errors: bad_parameter (limbs outside 1..8,
/// target_vertices outside [500, 2'000'000], unknown species).
Expected<GeneratedShape> generate_shape(const ShapeOptions& options);

}  // namespace topomatch
