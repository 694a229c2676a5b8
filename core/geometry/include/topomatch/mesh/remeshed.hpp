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

/// A coarse mesh refined by midpoint subdivision (each triangle split in
/// four, the surface unchanged point for point) until it has at least half
/// `target_vertices`: what every method describes in place of a mesh too
/// coarse for it (a 12-triangle box, a 200-vertex model from the web;
/// docs/mesh-input.md). Subdivision rather than isotropic remeshing: CGAL
/// 5.5's remeshing crashed in its tangential relaxation on a 310-vertex PSB
/// model. Errors: bad_parameter (target under 4), descriptor_failed.
Expected<Mesh> refined(const Mesh& mesh, std::size_t target_vertices);

}  // namespace topomatch
