// The mesh type of core. Including this header pulls in CGAL: only core's .cpp
// files and tests that work on meshes directly should include it; storage, api
// and server use the plain headers (read_mesh_report.hpp, analyze.hpp, ...).
#pragma once

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

namespace topomatch {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
/// A closed or bounded triangle mesh, one connected component, after read_mesh.
using Mesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;

}  // namespace topomatch
