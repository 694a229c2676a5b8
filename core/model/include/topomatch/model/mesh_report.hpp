// What reading and repairing a mesh found: sizes, topology, geometry, repairs.
#pragma once

#include "topomatch/model/mesh_format.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace topomatch {

struct MeshReport {
  MeshFormat format = MeshFormat::off;  ///< the format actually parsed (after sniffing)
  bool binary = false;                  ///< binary PLY or STL
  std::uint64_t input_bytes = 0;

  // As read, before repair.
  std::uint64_t input_vertices = 0;
  std::uint64_t input_faces = 0;  ///< polygons as read (before triangulation)

  // The cleaned mesh that core works on.
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;  ///< triangles
  std::uint64_t edges = 0;
  std::uint32_t boundary_loops = 0;
  std::int64_t genus = 0;  ///< from Euler: V - E + F = 2 - 2g - b
  std::array<double, 3> bbox_min{};
  std::array<double, 3> bbox_max{};
  double area = 0.0;

  // Repairs made on the way.
  std::uint32_t components_dropped = 0;  ///< connected components other than the largest by area
  double dropped_area = 0.0;             ///< the area those components held
  std::uint64_t duplicate_vertices_merged = 0;  ///< vertices at exactly the same position as another
  std::uint64_t isolated_vertices_removed = 0;   ///< vertices no face used (after dropping degenerate faces)
  std::uint64_t degenerate_faces_removed = 0;  ///< zero-area faces
  std::uint64_t duplicate_faces_removed = 0;
  std::uint64_t non_manifold_vertices_split = 0;
  std::uint64_t polygons_triangulated = 0;
  bool reoriented = false;                    ///< face orientation was made consistent
  std::vector<std::string> warnings;          ///< anything else a person should know
};

}  // namespace topomatch
