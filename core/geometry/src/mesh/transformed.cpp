#include "topomatch/mesh/transformed.hpp"

#include "topomatch/mesh/mesh.hpp"

#include <CGAL/Polygon_mesh_processing/orientation.h>

namespace topomatch {

Mesh transformed(const Mesh& mesh, const Matrix3& m) {
  Mesh out = mesh;
  for (const VertexIndex v : out.vertices()) {
    const Point3& p = out.point(v);
    out.point(v) = Point3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z(), m[3] * p.x() + m[4] * p.y() + m[5] * p.z(),
                          m[6] * p.x() + m[7] * p.y() + m[8] * p.z());
  }
  // A reflection turns outward normals inward; reversing every face restores them.
  if (determinant(m) < 0) CGAL::Polygon_mesh_processing::reverse_face_orientations(out);
  return out;
}

}  // namespace topomatch
