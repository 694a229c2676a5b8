#include "topomatch/api/encoded_display_mesh.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace topomatch::api {

namespace {
void put_u16(std::string& out, std::uint16_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>(v >> 8);
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out += static_cast<char>((v >> shift) & 0xff);
}
void put_f32(std::string& out, float v) { put_u32(out, std::bit_cast<std::uint32_t>(v)); }
std::uint32_t clamped_u32(std::uint64_t v) {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, std::numeric_limits<std::uint32_t>::max()));
}
}  // namespace

std::string encoded_display_mesh(const DisplayMesh& mesh) {
  std::array<float, 3> low{0, 0, 0}, high{0, 0, 0};
  if (!mesh.positions.empty()) low = high = mesh.positions.front();
  for (const auto& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(low[k], p[k]);
      high[k] = std::max(high[k], p[k]);
    }
  }
  const std::size_t v = mesh.positions.size(), t = mesh.triangles.size();
  const bool wide = v > 65536;
  std::string out;
  out.reserve(display_mesh_header_bytes + 6 * v + 2 + (wide ? 12 : 6) * t);
  out += display_mesh_magic;
  put_u32(out, clamped_u32(v));
  put_u32(out, clamped_u32(t));
  put_u32(out, clamped_u32(mesh.source_vertices));
  put_u32(out, clamped_u32(mesh.source_faces));
  std::array<float, 3> size{};
  for (int k = 0; k < 3; ++k) {
    size[k] = high[k] - low[k];
    put_f32(out, low[k]);
  }
  for (int k = 0; k < 3; ++k) put_f32(out, size[k]);
  for (const auto& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      const double unit = size[k] > 0 ? (static_cast<double>(p[k]) - low[k]) / size[k] : 0.0;
      put_u16(out, static_cast<std::uint16_t>(std::lround(std::clamp(unit, 0.0, 1.0) * 65535.0)));
    }
  }
  while (out.size() % 4 != 0) out += '\0';
  for (const auto& triangle : mesh.triangles) {
    for (const std::uint32_t index : triangle) {
      if (wide) {
        put_u32(out, index);
      } else {
        put_u16(out, static_cast<std::uint16_t>(index));
      }
    }
  }
  return out;
}

}  // namespace topomatch::api
