// The mesh as a weighted edge graph with ordered one-rings, built once per mesh
// and shared by every shortest-path run and the level-set sweep (section 3).
#pragma once

#include "topomatch/mesh/mesh_fwd.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// Compressed adjacency of a triangle mesh. Vertex i's neighbours are
/// `neighbors[offsets[i] .. offsets[i+1])`, in the cyclic order of its one-ring
/// (consecutive entries share a face). For a boundary vertex the ring is an
/// open chain: the first and last entries do not share a face.
struct MeshGraph {
  std::vector<std::uint32_t> offsets;           ///< vertex_count() + 1 entries
  std::vector<std::uint32_t> neighbors;         ///< 2 * edges entries
  std::vector<double> lengths;                  ///< Euclidean length of each neighbors[] edge, > 0
  std::vector<double> areas;                    ///< per vertex: 1/3 of its incident face areas
  std::vector<std::uint8_t> on_boundary;        ///< per vertex: 1 when its one-ring is open
  std::vector<std::array<double, 3>> positions; ///< per vertex
  double total_area = 0.0;

  std::size_t vertex_count() const noexcept { return areas.size(); }
  std::span<const std::uint32_t> ring(std::uint32_t v) const noexcept {
    return {neighbors.data() + offsets[v], neighbors.data() + offsets[v + 1]};
  }
  std::span<const double> ring_lengths(std::uint32_t v) const noexcept {
    return {lengths.data() + offsets[v], lengths.data() + offsets[v + 1]};
  }
};

/// The graph of `mesh` (a triangle mesh from read_mesh or generate_shape;
/// vertex indices are kept, removed elements must have been collected).
/// Zero-length edges get a tiny positive length so that shortest paths never
/// tie at zero. Asserts that the mesh has no garbage.
MeshGraph mesh_graph(const Mesh& mesh);

}  // namespace topomatch
