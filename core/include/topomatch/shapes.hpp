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

/// A closed, one-component mesh of the designed genus with
/// options.target_vertices vertices within 10% (2% in practice), and its
/// ground truth (docs/shapes.md). Deterministic for equal options, within a
/// process and across runs. About 0.15-0.3 s of CPU at 5k vertices, 2.6 s at
/// 100k. Errors: bad_parameter (limbs outside 1..8, target_vertices outside
/// [500, 2'000'000], unknown species); internal_error when CGAL fails or the
/// mesh fails its own checks (a bug).
Expected<GeneratedShape> generate_shape(const ShapeOptions& options);

}  // namespace topomatch
