// The mesh type of core, defined. Including this header pulls in CGAL: only
// core's .cpp files that walk a mesh, and tests that build meshes, include it;
// headers that merely pass a Mesh along include mesh_fwd.hpp.
#pragma once

#include "topomatch/mesh/mesh_fwd.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <type_traits>

namespace topomatch {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;

static_assert(std::is_same_v<Mesh, CGAL::Surface_mesh<Point3>>, "mesh_fwd.hpp names another type");

}  // namespace topomatch
