// Internal: the measured part of a MeshReport, shared by read_mesh.cpp (the
// mesh as repaired) and analyze.cpp (a transformed or decimated variant).
#pragma once

#include "topomatch/mesh/mesh.hpp"
#include "topomatch/model/mesh_report.hpp"

namespace topomatch::detail {

/// Sets the fields of `report` that describe `mesh` itself: vertices, faces,
/// edges, boundary_loops, genus, bbox_min, bbox_max, area. Leaves the rest
/// (format, input sizes, repairs, warnings) alone. `mesh` may hold garbage.
void measure(const Mesh& mesh, MeshReport& report);

}  // namespace topomatch::detail
