// Internal: a mesh's faces as corner coordinates, and the few measures of
// them the descriptors that sample or rasterise its surface share (D2, the
// shape term).
#pragma once

#include "topomatch/mesh/mesh.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace topomatch::detail {

struct Triangle {
  std::array<double, 3> a, b, c;
};

/// Each face's first three corners, in face order (a face of fewer is left out).
inline std::vector<Triangle> face_triangles(const Mesh& mesh) {
  std::vector<Triangle> out;
  out.reserve(mesh.number_of_faces());
  for (const FaceIndex f : mesh.faces()) {
    std::array<std::array<double, 3>, 3> corner{};
    std::size_t n = 0;
    for (const VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (n == 3) break;
      const Point3& p = mesh.point(v);
      corner[n++] = {p.x(), p.y(), p.z()};
    }
    if (n == 3) out.push_back({corner[0], corner[1], corner[2]});
  }
  return out;
}

/// Half the length of (b - a) x (c - a).
inline double area_of(const Triangle& t) {
  const double u0 = t.b[0] - t.a[0], u1 = t.b[1] - t.a[1], u2 = t.b[2] - t.a[2];
  const double v0 = t.c[0] - t.a[0], v1 = t.c[1] - t.a[1], v2 = t.c[2] - t.a[2];
  const double n0 = u1 * v2 - u2 * v1, n1 = u2 * v0 - u0 * v2, n2 = u0 * v1 - u1 * v0;
  return 0.5 * std::sqrt(n0 * n0 + n1 * n1 + n2 * n2);
}

inline std::array<double, 3> sub(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
}
inline double dot(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
}

/// The surface's area and area centroid (the centroid is 0 where the area is not positive).
struct AreaCentroid {
  std::array<double, 3> centre{};
  double area = 0.0;
};
inline AreaCentroid area_centroid(const std::vector<Triangle>& triangles) {
  AreaCentroid out;
  for (const Triangle& t : triangles) {
    const double a = area_of(t);
    out.area += a;
    for (std::size_t k = 0; k < 3; ++k) out.centre[k] += a * (t.a[k] + t.b[k] + t.c[k]) / 3.0;
  }
  if (!(out.area > 0.0)) return {{}, out.area};
  for (double& x : out.centre) x /= out.area;
  return out;
}

}  // namespace topomatch::detail
