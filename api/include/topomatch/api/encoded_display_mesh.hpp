// The wire form of a DisplayMesh, what GET /models/{id}/mesh and POST /mesh
// answer (application/vnd.topomatch.mesh; docs/api.md): a fixed header, then
// positions quantized to 16 bits within the bounding box, then 16- or 32-bit
// triangle indices. About 6 bytes per vertex and 6 (or 12) per triangle,
// against 12 and 12 for float positions and 32-bit indices.
#pragma once

#include "topomatch/mesh/display_mesh.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace topomatch::api {

inline constexpr std::string_view display_mesh_media_type = "application/vnd.topomatch.mesh";
/// The first four bytes; the digit is the format version.
inline constexpr std::string_view display_mesh_magic = "TMM1";
inline constexpr std::size_t display_mesh_header_bytes = 44;

/// Little-endian throughout:
///   0  "TMM1"
///   4  u32 vertex count V        8  u32 triangle count T
///   12 u32 vertices of the source mesh   16 u32 faces of the source mesh
///   20 f32[3] the box's low corner       32 f32[3] the box's size (>= 0)
///   44 u16[3V] positions: low + size * q / 65535 per axis
///   then 0 or 2 zero bytes, so that the indices start at a multiple of 4,
///   then u16[3T] indices when V <= 65536, else u32[3T].
std::string encoded_display_mesh(const DisplayMesh& mesh);

}  // namespace topomatch::api
