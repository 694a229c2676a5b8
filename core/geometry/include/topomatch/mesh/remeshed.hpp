// A copy of a mesh with a tessellation of its own: the remeshing variant of
// the invariance measurements (docs/evaluation.md).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

#include <cstddef>

namespace topomatch {

/// Isotropic remeshing (CGAL Polygon_mesh_processing, 3 iterations of
/// split, collapse, flip and tangential relaxation, projected back onto the
/// input surface) to edges of `edge_factor` times the mean edge length of
/// `mesh`: at factor 1 about as many vertices, none where they were.
/// Errors: bad_parameter (factor outside [0.25, 4]), descriptor_failed (not
/// a triangle mesh, or the result not a valid mesh).
Expected<Mesh> remeshed(const Mesh& mesh, double edge_factor);

/// A coarse mesh refined by the same isotropic remeshing to about
/// `target_vertices` vertices (edges of sqrt(2 area / (sqrt(3) target)),
/// what equilateral triangles of that many vertices would have): what every
/// method describes in place of a mesh too coarse for it (a 12-vertex box, a
/// 300-vertex model from the web; docs/mesh-input.md). Errors as remeshed.
Expected<Mesh> refined(const Mesh& mesh, std::size_t target_vertices);

}  // namespace topomatch
