// A simplified copy of a mesh: the decimated variants of the paper's
// robustness protocol (section 5), and a cheaper mesh for costly stages.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// Edge-collapse decimation (CGAL Surface_mesh_simplification, Lindstrom-Turk
/// cost and placement) keeping about `keep_fraction` of the vertices,
/// 0 < keep_fraction <= 1. The result is a valid closed mesh when the input
/// is. Error descriptor_failed when the simplification cannot proceed.
Expected<Mesh> decimated(const Mesh& mesh, double keep_fraction);

}  // namespace topomatch
