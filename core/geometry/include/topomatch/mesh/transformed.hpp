// A mesh under a linear map of space: the rotated and non-uniformly scaled
// variants of the paper's robustness protocol (section 5).
#pragma once

#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// A copy of `mesh` with every vertex p replaced by m * p. Orientation is
/// flipped back when det(m) < 0 so that outward normals stay outward.
Mesh transformed(const Mesh& mesh, const Matrix3& m);

}  // namespace topomatch
