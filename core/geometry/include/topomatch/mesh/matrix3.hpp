// 3x3 linear maps of space, as plain numbers: what the robustness protocol's
// variants and the invariance tests apply to a mesh (transformed.hpp).
#pragma once

#include <array>

namespace topomatch {

/// Row-major 3x3 matrix.
using Matrix3 = std::array<double, 9>;

/// Rotation by `radians` about axis 0 (x), 1 (y) or 2 (z).
Matrix3 rotation_matrix(int axis, double radians);

/// diag(sx, sy, sz).
Matrix3 scaling_matrix(double sx, double sy, double sz);

/// The determinant of `m`.
double determinant(const Matrix3& m) noexcept;

}  // namespace topomatch
