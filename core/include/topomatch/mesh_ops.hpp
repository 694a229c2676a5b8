// Mesh variants for invariance tests and the paper's robustness protocol
// (section 5): linear maps and decimation. Needs CGAL (mesh.hpp).
#pragma once

#include "topomatch/error.hpp"
#include "topomatch/mesh.hpp"

#include <array>

namespace topomatch {

/// Row-major 3x3 matrix.
using Matrix3 = std::array<double, 9>;

/// Rotation by `radians` about axis 0 (x), 1 (y) or 2 (z).
Matrix3 rotation_matrix(int axis, double radians);
/// diag(sx, sy, sz).
Matrix3 scaling_matrix(double sx, double sy, double sz);

/// A copy of `mesh` with every vertex p replaced by m * p. Orientation is
/// flipped back when det(m) < 0 so that outward normals stay outward.
Mesh transformed(const Mesh& mesh, const Matrix3& m);

/// Edge-collapse decimation (CGAL Surface_mesh_simplification) keeping about
/// `keep_fraction` of the vertices, 0 < keep_fraction <= 1. The result is a
/// valid closed mesh when the input is. Error descriptor_failed when the
/// simplification cannot proceed.
Expected<Mesh> decimated(const Mesh& mesh, double keep_fraction);

}  // namespace topomatch
