// A copy of a mesh with a tessellation of its own: the remeshing variant of
// the invariance measurements (docs/evaluation.md).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// Isotropic remeshing (CGAL Polygon_mesh_processing, 3 iterations of
/// split, collapse, flip and tangential relaxation, projected back onto the
/// input surface) to edges of `edge_factor` times the mean edge length of
/// `mesh`: at factor 1 about as many vertices, none where they were.
/// Errors: bad_parameter (factor outside [0.25, 4]), descriptor_failed (not
/// a triangle mesh, or the result not a valid mesh).
Expected<Mesh> remeshed(const Mesh& mesh, double edge_factor);

}  // namespace topomatch
