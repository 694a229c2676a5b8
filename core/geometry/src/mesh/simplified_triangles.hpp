// Private to core: the meshoptimizer step that the spectral method's
// canonical copy and the web page's display mesh share.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// A triangle list over a subset of a mesh's vertices, renumbered in order
/// of first use: `source[i]` is the mesh vertex that new vertex i is.
struct SimplifiedTriangles {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> source;
};

/// `indices` (3 per triangle, into `positions`: 3 floats per vertex, `n`
/// vertices) simplified by meshoptimizer's edge collapse (original vertices
/// kept in place) towards `max_vertices` when there are more, then
/// renumbered. On a closed surface each collapse removes one vertex and two
/// faces, which sets the face target; the error bound of 1 (the whole
/// extent) lets that target decide alone. May throw std::bad_alloc.
SimplifiedTriangles simplified_triangles(std::vector<unsigned int> indices, std::span<const float> positions,
                                         std::size_t n, std::size_t max_vertices);

}  // namespace topomatch
