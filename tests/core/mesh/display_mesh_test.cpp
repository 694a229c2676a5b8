#include "topomatch/mesh/display_mesh.hpp"

#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include "test_meshes.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <utility>

namespace {

std::set<std::array<float, 3>> float_vertices(const topomatch::Mesh& mesh) {
  std::set<std::array<float, 3>> out;
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.insert({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  return out;
}

/// Every undirected edge of the triangles with the number of triangles using
/// it in each direction: a closed, consistently oriented surface uses each
/// edge once each way.
std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> edge_uses(const topomatch::DisplayMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> uses;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      auto& use = uses[std::minmax(a, b)];
      (a < b ? use.first : use.second) += 1;
    }
  }
  return uses;
}

}  // namespace

TEST_CASE("display_mesh keeps a mesh under the limit whole", "[core][display_mesh]") {
  const auto sphere = topomatch::testing::icosphere(2);  // 162 vertices, 320 faces
  auto shown = topomatch::display_mesh(sphere, 1000);
  REQUIRE(shown);
  CHECK(shown->source_vertices == 162);
  CHECK(shown->source_faces == 320);
  CHECK(shown->positions.size() == 162);
  CHECK(shown->triangles.size() == 320);
  const auto original = float_vertices(sphere);
  CHECK(std::set<std::array<float, 3>>(shown->positions.begin(), shown->positions.end()) == original);
}

TEST_CASE("display_mesh simplifies to about the limit with unmoved vertices and the same topology",
          "[core][display_mesh]") {
  const auto sphere = topomatch::testing::icosphere(4);  // 2562 vertices
  auto shown = topomatch::display_mesh(sphere, 500);
  REQUIRE(shown);
  CHECK(shown->source_vertices == 2562);
  CHECK(shown->positions.size() <= 550);
  CHECK(shown->positions.size() >= 400);
  const auto original = float_vertices(sphere);
  for (const auto& p : shown->positions) CHECK(original.count(p) == 1);
  // Closed and oriented as before: each edge once each way, Euler characteristic 2.
  const auto uses = edge_uses(*shown);
  for (const auto& [edge, use] : uses) CHECK(use == std::pair{1, 1});
  const auto euler = static_cast<long>(shown->positions.size()) - static_cast<long>(uses.size()) +
                     static_cast<long>(shown->triangles.size());
  CHECK(euler == 2);
}

TEST_CASE("display_mesh reads bytes as read_mesh does and refuses bad ones", "[core][display_mesh]") {
  const auto torus = topomatch::testing::torus(1.0, 0.4, 40, 20);
  const std::string off = topomatch::mesh_bytes(torus, topomatch::MeshFormat::off);
  auto shown = topomatch::display_mesh(std::as_bytes(std::span(off.data(), off.size())), std::nullopt, {}, 300);
  REQUIRE(shown);
  CHECK(shown->source_vertices == 800);
  CHECK(shown->positions.size() <= 330);
  const auto uses = edge_uses(*shown);
  const auto euler = static_cast<long>(shown->positions.size()) - static_cast<long>(uses.size()) +
                     static_cast<long>(shown->triangles.size());
  CHECK(euler == 0);  // still a torus

  // A query's reader simplifies above its limit: the source counts stay the file's.
  topomatch::ReadOptions query;
  query.simplify_above = 400;
  auto simplified = topomatch::display_mesh(std::as_bytes(std::span(off.data(), off.size())), std::nullopt, query, 300);
  REQUIRE(simplified);
  CHECK(simplified->source_vertices == 800);
  CHECK(simplified->source_faces == 1600);

  const std::string broken = "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  auto refused = topomatch::display_mesh(std::as_bytes(std::span(broken.data(), broken.size())), std::nullopt, {}, 300);
  REQUIRE_FALSE(refused);
  CHECK(refused.error().code == topomatch::ErrorCode::parse_error);
}
