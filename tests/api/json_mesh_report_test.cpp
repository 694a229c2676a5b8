#include "topomatch/api/json_mesh_report.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

TEST_CASE("MeshReport to JSON names every field", "[api][json_mesh_report]") {
  topomatch::MeshReport report;
  report.format = topomatch::MeshFormat::stl;
  report.binary = true;
  report.input_bytes = 684;
  report.input_vertices = 24;
  report.input_faces = 12;
  report.vertices = 8;
  report.faces = 12;
  report.edges = 18;
  report.genus = 0;
  report.bbox_min = {-1, -2, -3};
  report.bbox_max = {1, 2, 3};
  report.area = 6.5;
  report.components_dropped = 2;
  report.dropped_area = 0.25;
  report.duplicate_vertices_merged = 16;
  report.reoriented = true;
  report.warnings = {"something"};

  const nlohmann::json j = report;
  CHECK(j.at("format") == "stl");
  CHECK(j.at("binary") == true);
  CHECK(j.at("input_bytes") == 684);
  CHECK(j.at("input_vertices") == 24);
  CHECK(j.at("vertices") == 8);
  CHECK(j.at("faces") == 12);
  CHECK(j.at("edges") == 18);
  CHECK(j.at("boundary_loops") == 0);
  CHECK(j.at("genus") == 0);
  CHECK(j.at("bbox").at("min") == nlohmann::json::array({-1.0, -2.0, -3.0}));
  CHECK(j.at("bbox").at("max") == nlohmann::json::array({1.0, 2.0, 3.0}));
  CHECK(j.at("area") == 6.5);
  const auto& repairs = j.at("repairs");
  CHECK(repairs.at("components_dropped") == 2);
  CHECK(repairs.at("dropped_area") == 0.25);
  CHECK(repairs.at("duplicate_vertices_merged") == 16);
  CHECK(repairs.at("isolated_vertices_removed") == 0);
  CHECK(repairs.at("degenerate_faces_removed") == 0);
  CHECK(repairs.at("duplicate_faces_removed") == 0);
  CHECK(repairs.at("non_manifold_vertices_split") == 0);
  CHECK(repairs.at("polygons_triangulated") == 0);
  CHECK(repairs.at("reoriented") == true);
  CHECK(j.at("warnings") == nlohmann::json::array({"something"}));
}
