#include "topomatch/mesh/matrix3.hpp"

#include <cassert>
#include <cmath>

namespace topomatch {

Matrix3 rotation_matrix(int axis, double radians) {
  assert(axis >= 0 && axis <= 2);
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  switch (axis) {
    case 0: return {1, 0, 0, 0, c, -s, 0, s, c};
    case 1: return {c, 0, s, 0, 1, 0, -s, 0, c};
    default: return {c, -s, 0, s, c, 0, 0, 0, 1};
  }
}

Matrix3 scaling_matrix(double sx, double sy, double sz) { return {sx, 0, 0, 0, sy, 0, 0, 0, sz}; }

double determinant(const Matrix3& m) noexcept {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

}  // namespace topomatch
