// The JSON form of a MeshReport, shared by `check --json`, `describe --json` and
// the HTTP answers so that every surface names the fields the same way.
#pragma once

#include "topomatch/model/mesh_report.hpp"

#include <nlohmann/json_fwd.hpp>

namespace topomatch {

/// nlohmann ADL hook: `nlohmann::json j = report;`. The object is
/// {format, binary, input_bytes, input_vertices, input_faces, vertices, faces,
/// edges, boundary_loops, genus, bbox: {min: [x,y,z], max: [x,y,z]}, area,
/// repairs: {components_dropped, dropped_area, duplicate_vertices_merged,
/// isolated_vertices_removed, degenerate_faces_removed, duplicate_faces_removed,
/// non_manifold_vertices_split, polygons_triangulated, reoriented}, warnings: [..]}.
/// Lengths and areas are in the file's own units.
void to_json(nlohmann::json& j, const MeshReport& report);

}  // namespace topomatch
