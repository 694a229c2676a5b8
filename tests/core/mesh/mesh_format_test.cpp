#include "topomatch/model/mesh_report.hpp"

#include <catch2/catch.hpp>

using topomatch::MeshFormat;

TEST_CASE("format names round-trip and accept extensions", "[core][mesh_report]") {
  for (const MeshFormat f : {MeshFormat::off, MeshFormat::obj, MeshFormat::ply, MeshFormat::stl})
    CHECK(topomatch::mesh_format_from_name(topomatch::to_string(f)) == f);
  CHECK(topomatch::mesh_format_from_name(".STL") == MeshFormat::stl);
  CHECK(topomatch::mesh_format_from_name("Ply") == MeshFormat::ply);
  CHECK_FALSE(topomatch::mesh_format_from_name("").has_value());
  CHECK_FALSE(topomatch::mesh_format_from_name(".").has_value());
  CHECK_FALSE(topomatch::mesh_format_from_name("offf").has_value());
  CHECK_FALSE(topomatch::mesh_format_from_name("gltf").has_value());
}
