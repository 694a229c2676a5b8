#include "topomatch/api/encoded_display_mesh.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

using namespace topomatch;
using namespace topomatch::api;

namespace {

/// A reader of the format as docs/api.md describes it, written apart from the encoder.
struct DecodedMesh {
  std::uint32_t vertices = 0, triangles = 0, source_vertices = 0, source_faces = 0;
  std::array<float, 3> low{}, size{};
  std::vector<std::array<double, 3>> positions;
  std::vector<std::uint32_t> indices;
};

DecodedMesh decoded(const std::string& bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + i));
    return v;
  };
  auto u16 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes.at(at)) |
                                      (static_cast<unsigned char>(bytes.at(at + 1)) << 8));
  };
  auto f32 = [&](std::size_t at) {
    const std::uint32_t bits = u32(at);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  REQUIRE(bytes.substr(0, 4) == "TMM1");
  DecodedMesh m;
  m.vertices = u32(4);
  m.triangles = u32(8);
  m.source_vertices = u32(12);
  m.source_faces = u32(16);
  for (int k = 0; k < 3; ++k) {
    m.low[k] = f32(20 + 4 * k);
    m.size[k] = f32(32 + 4 * k);
  }
  std::size_t at = 44;
  for (std::uint32_t v = 0; v < m.vertices; ++v) {
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k, at += 2) p[k] = m.low[k] + m.size[k] * u16(at) / 65535.0;
    m.positions.push_back(p);
  }
  at = (at + 3) / 4 * 4;
  const bool wide = m.vertices > 65536;
  for (std::uint32_t i = 0; i < 3 * m.triangles; ++i, at += wide ? 4 : 2) m.indices.push_back(wide ? u32(at) : u16(at));
  CHECK(at == bytes.size());
  return m;
}

}  // namespace

TEST_CASE("encoded_display_mesh: header, quantized positions within half a step, 16-bit indices",
          "[api][encoded_display_mesh]") {
  DisplayMesh mesh;
  mesh.positions = {{-1.0f, 2.0f, 0.5f}, {3.0f, 2.5f, 0.5f}, {0.1234f, 2.25f, 0.5f}};  // odd count: padded
  mesh.triangles = {{0, 1, 2}, {2, 1, 0}};
  mesh.source_vertices = 3000;
  mesh.source_faces = 5996;
  const std::string bytes = encoded_display_mesh(mesh);
  CHECK(bytes.size() == 44 + 18 + 2 + 12);
  const DecodedMesh m = decoded(bytes);
  CHECK(m.vertices == 3);
  CHECK(m.triangles == 2);
  CHECK(m.source_vertices == 3000);
  CHECK(m.source_faces == 5996);
  CHECK(m.low == std::array<float, 3>{-1.0f, 2.0f, 0.5f});
  CHECK(m.size == std::array<float, 3>{4.0f, 0.5f, 0.0f});
  for (std::size_t v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) {
      const double step = m.size[k] / 65535.0;
      CHECK(std::abs(m.positions[v][k] - mesh.positions[v][k]) <= step / 2 + 1e-6);
    }
  }
  CHECK(m.indices == std::vector<std::uint32_t>{0, 1, 2, 2, 1, 0});
}

TEST_CASE("encoded_display_mesh uses 32-bit indices above 65536 vertices", "[api][encoded_display_mesh]") {
  DisplayMesh mesh;
  for (int i = 0; i < 70'000; ++i) mesh.positions.push_back({static_cast<float>(i), 0.0f, 1.0f});
  mesh.triangles = {{0, 65'536, 69'999}};
  const std::string bytes = encoded_display_mesh(mesh);
  CHECK(bytes.size() == 44 + 6 * 70'000 + 12);
  const DecodedMesh m = decoded(bytes);
  CHECK(m.indices == std::vector<std::uint32_t>{0, 65'536, 69'999});
  CHECK(std::abs(m.positions[69'999][0] - 69'999.0) < 1.0);
  CHECK(m.positions[5][2] == 1.0);  // a flat axis: size 0, every q 0
}
