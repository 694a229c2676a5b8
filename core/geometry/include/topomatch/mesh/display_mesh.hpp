// A copy of a mesh small enough to draw in a browser. The vertices it keeps
// are the mesh's own, unmoved, so that a topological point (a vertex of the
// full mesh) still lies on or next to the drawn surface. Plain header: the
// api layer calls it with the uploaded or stored bytes.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/mesh_format.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace topomatch {

struct DisplayMesh {
  std::vector<std::array<float, 3>> positions;          ///< a subset of the mesh's vertices, in its coordinates
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into positions, oriented as the mesh's faces
  std::uint64_t source_vertices = 0;                    ///< of the mesh it was made from
  std::uint64_t source_faces = 0;
};

/// `mesh` (a triangle mesh, garbage collected) with at most about
/// `max_vertices` vertices: unchanged when it has no more, else simplified by
/// meshoptimizer's edge collapse (quadric error, kept vertices not moved,
/// topology kept), which may stop above the target where collapsing would
/// change the topology. Unreferenced vertices are dropped. `max_vertices`
/// below 4 counts as 4. Errors: descriptor_failed (no face left).
Expected<DisplayMesh> display_mesh(const Mesh& mesh, std::size_t max_vertices);

/// The mesh file `bytes` read and repaired as read_mesh does with `read`
/// (so that its vertices are those the descriptor's points refer to), then as
/// above; source_vertices and source_faces are the file's as read (before
/// any simplification `read` asks for). Safe on untrusted input. Errors: those
/// of read_mesh, descriptor_failed.
Expected<DisplayMesh> display_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                                   const ReadOptions& read, std::size_t max_vertices);

}  // namespace topomatch
