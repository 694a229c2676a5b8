// Linear variants of a mesh for the paper's robustness protocol (section 5:
// rotated and non-uniformly scaled copies of every model). Decimation is in
// mesh_decimate.cpp: its templates are heavy.
#include "topomatch/mesh_ops.hpp"

#include <CGAL/Polygon_mesh_processing/orientation.h>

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

Mesh transformed(const Mesh& mesh, const Matrix3& m) {
  Mesh out = mesh;
  for (const VertexIndex v : out.vertices()) {
    const Point3& p = out.point(v);
    out.point(v) = Point3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z(), m[3] * p.x() + m[4] * p.y() + m[5] * p.z(),
                          m[6] * p.x() + m[7] * p.y() + m[8] * p.z());
  }
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  // A reflection turns outward normals inward; reversing every face restores them.
  if (det < 0) CGAL::Polygon_mesh_processing::reverse_face_orientations(out);
  return out;
}

}  // namespace topomatch
