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
  // What the surface described is (docs/mesh-input.md): the repaired mesh as
  // is, a watertight wrap of all its parts, and/or a refinement of either.
  // vertices, faces, edges, area and box above are those of the surface
  // described.
  std::uint32_t wrapped_parts = 0;  ///< parts joined by the wrap; 0: not wrapped
  double wrap_alpha = 0.0;          ///< the wrap's alpha and offset, in mesh units (0: not wrapped)
  double wrap_offset = 0.0;
  std::uint64_t refined_from = 0;   ///< vertices before refinement; 0: not refined
  std::vector<std::string> warnings;          ///< anything else a person should know
};

}  // namespace topomatch
