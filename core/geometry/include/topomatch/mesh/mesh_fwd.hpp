// The name of core's mesh type without its definition: a header that only
// passes a Mesh by reference includes this and stays free of CGAL's headers
// (docs/architecture.md). mesh.hpp checks that the two agree.
#pragma once

namespace CGAL {
template <class FT>
struct Simple_cartesian;
template <class R>
class Point_3;
template <class P>
class Surface_mesh;
}  // namespace CGAL

namespace topomatch {

/// A closed or bounded triangle mesh, one connected component, after read_mesh.
using Mesh = CGAL::Surface_mesh<CGAL::Point_3<CGAL::Simple_cartesian<double>>>;

}  // namespace topomatch
