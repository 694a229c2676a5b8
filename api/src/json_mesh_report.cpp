#include "topomatch/api/json_mesh_report.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace topomatch {

void to_json(nlohmann::json& j, const MeshReport& report) {
  using json = nlohmann::json;
  const auto xyz = [](const std::array<double, 3>& p) { return json::array({p[0], p[1], p[2]}); };
  j = json{{"format", std::string(to_string(report.format))},
           {"binary", report.binary},
           {"input_bytes", report.input_bytes},
           {"input_vertices", report.input_vertices},
           {"input_faces", report.input_faces},
           {"vertices", report.vertices},
           {"faces", report.faces},
           {"edges", report.edges},
           {"boundary_loops", report.boundary_loops},
           {"genus", report.genus},
           {"bbox", {{"min", xyz(report.bbox_min)}, {"max", xyz(report.bbox_max)}}},
           {"area", report.area},
           {"repairs",
            {{"components_dropped", report.components_dropped},
             {"dropped_area", report.dropped_area},
             {"duplicate_vertices_merged", report.duplicate_vertices_merged},
             {"isolated_vertices_removed", report.isolated_vertices_removed},
             {"degenerate_faces_removed", report.degenerate_faces_removed},
             {"duplicate_faces_removed", report.duplicate_faces_removed},
             {"non_manifold_vertices_split", report.non_manifold_vertices_split},
             {"polygons_triangulated", report.polygons_triangulated},
             {"reoriented", report.reoriented}}},
           {"surface",
            {{"described", report.wrapped_parts > 0 ? (report.refined_from > 0 ? "wrapped, refined" : "wrapped")
                                                   : (report.refined_from > 0 ? "refined" : "as read")},
             {"wrapped_parts", report.wrapped_parts},
             {"wrap_alpha", report.wrap_alpha},
             {"wrap_offset", report.wrap_offset},
             {"refined_from", report.refined_from}}},
           {"warnings", report.warnings}};
}

}  // namespace topomatch
