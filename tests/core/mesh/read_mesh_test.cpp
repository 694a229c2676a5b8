#include "topomatch/mesh/read_mesh.hpp"

#include "read_text.hpp"
#include "topomatch/base/cpu_budget.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include "test_support.hpp"

#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

using topomatch::ErrorCode;
using topomatch::MeshFormat;
using topomatch::testing::as_bytes;
using topomatch::testing::octahedron_off;

using topomatch::testing::read_text;

namespace {

// Unit cube as 6 outward quads, vertices 0..7 with bit 0 = x, bit 1 = y, bit 2 = z.
const char* const cube_quads_off =
    "OFF\n8 6 0\n"
    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

topomatch::Mesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  topomatch::Mesh mesh;
  const double p[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<topomatch::VertexIndex> v;
  for (const auto& q : p) v.push_back(mesh.add_vertex(topomatch::Point3(q[0], q[1], q[2])));
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (const auto& q : f) mesh.add_face(v[q[0]], v[q[1]], v[q[2]]);
  return mesh;
}

void check_octahedron(const topomatch::MeshReport& r) {
  CHECK(r.vertices == 6);
  CHECK(r.faces == 8);
  CHECK(r.edges == 12);
  CHECK(r.genus == 0);
  CHECK(r.boundary_loops == 0);
  CHECK(r.area == Approx(8 * std::sqrt(3.0) / 2));
  CHECK(r.bbox_min == std::array<double, 3>{-1, -1, -1});
  CHECK(r.bbox_max == std::array<double, 3>{1, 1, 1});
}

void check_refusal(const topomatch::Expected<topomatch::LoadedMesh>& result, ErrorCode code,
                   std::string_view message_part = {}) {
  REQUIRE_FALSE(result.has_value());
  INFO(topomatch::to_string(result.error().code) << ": " << result.error().message);
  CHECK(result.error().code == code);
  CHECK(result.error().message.find(message_part) != std::string::npos);
}

}  // namespace

TEST_CASE("OFF octahedron reads with full report", "[core][read_mesh]") {
  const auto result = read_text(octahedron_off);
  REQUIRE(result.has_value());
  const auto& r = result->report;
  CHECK(r.format == MeshFormat::off);
  CHECK_FALSE(r.binary);
  CHECK(r.input_vertices == 6);
  CHECK(r.input_faces == 8);
  CHECK_FALSE(r.reoriented);
  CHECK(r.components_dropped == 0);
  check_octahedron(r);
  CHECK(CGAL::is_closed(result->mesh));
  CHECK(CGAL::is_triangle_mesh(result->mesh));
}

TEST_CASE("OFF variants: comments, counts on the header line, COFF colours", "[core][read_mesh]") {
  const std::string off =
      "# a comment first\nCOFF 4 4 6 # inline\n"
      "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n"
      "3 0 2 1 1 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const auto result = read_text(off);
  REQUIRE(result.has_value());
  CHECK(result->report.faces == 4);
  CHECK(result->report.vertices == 4);
}

TEST_CASE("quad cube is triangulated", "[core][read_mesh]") {
  const auto result = read_text(cube_quads_off);
  REQUIRE(result.has_value());
  const auto& r = result->report;
  CHECK(r.polygons_triangulated == 6);
  CHECK(r.input_faces == 6);
  CHECK(r.faces == 12);
  CHECK(r.vertices == 8);
  CHECK(r.genus == 0);
  CHECK(r.area == Approx(6.0));
  CHECK_FALSE(r.reoriented);
}

TEST_CASE("every format, ASCII and binary, reads the same icosahedron", "[core][read_mesh]") {
  const auto mesh = icosahedron();
  struct Case {
    MeshFormat format;
    bool binary;
  };
  for (const Case c : {Case{MeshFormat::off, false}, Case{MeshFormat::obj, false}, Case{MeshFormat::ply, false},
                       Case{MeshFormat::ply, true}, Case{MeshFormat::stl, false}, Case{MeshFormat::stl, true}}) {
    INFO(topomatch::to_string(c.format) << (c.binary ? " binary" : " ascii"));
    const std::string bytes = topomatch::mesh_bytes(mesh, c.format, c.binary);
    // No hint: the content alone decides.
    const auto result = read_text(bytes);
    if (!result) FAIL(result.error().message);
    const auto& r = result->report;
    CHECK(r.format == c.format);
    CHECK(r.binary == c.binary);
    CHECK(r.vertices == 12);
    CHECK(r.faces == 20);
    CHECK(r.genus == 0);
    CHECK(r.input_bytes == bytes.size());
    CHECK_FALSE(r.reoriented);
    CHECK(r.warnings.empty());
    CHECK(r.area == Approx(20 * std::sqrt(3.0)).epsilon(1e-6));
  }
}

TEST_CASE("a wrong extension hint is overridden by the content", "[core][read_mesh]") {
  const auto result = read_text(octahedron_off, MeshFormat::stl);
  REQUIRE(result.has_value());
  CHECK(result->report.format == MeshFormat::off);
  REQUIRE(result->report.warnings.size() == 1);
  CHECK(result->report.warnings[0].find("not stl") != std::string::npos);
}

TEST_CASE("binary STL whose header starts with 'solid' is read as binary", "[core][read_mesh]") {
  std::string stl = topomatch::mesh_bytes(icosahedron(), MeshFormat::stl, true);
  std::memcpy(stl.data(), "solid trap", 10);
  const auto result = read_text(stl);
  REQUIRE(result.has_value());
  CHECK(result->report.binary);
  CHECK(result->report.vertices == 12);
}

TEST_CASE("OBJ with v/vt/vn, negative indices and other statements", "[core][read_mesh]") {
  const std::string obj =
      "# octahedron\nmtllib x.mtl\no thing\n"
      "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1 1.0\nvt 0 0\nvn 0 0 1\ng group\ns off\nusemtl m\n"
      "f 1/1/1 3/1/1 5/1/1\nf 3//1 2//1 5//1\nf -5/1 -3/1 -2/1\nf 4 1 5\n"
      "f 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  const auto result = read_text(obj);
  REQUIRE(result.has_value());
  CHECK(result->report.format == MeshFormat::obj);
  check_octahedron(result->report);
}

TEST_CASE("PLY with extra properties, other elements, vertex_index, big endian", "[core][read_mesh]") {
  const std::string header =
      "ply\nformat ascii 1.0\ncomment test\nelement vertex 6\nproperty uchar red\nproperty float z\n"
      "property float y\nproperty float x\nelement face 8\nproperty uchar flags\n"
      "property list int uint vertex_index\nproperty list uchar float uv\nelement edge 1\nproperty int a\nend_header\n";
  const std::string body =
      "1 0 0 1\n1 0 0 -1\n1 0 1 0\n1 0 -1 0\n1 1 0 0\n1 -1 0 0\n"
      "0 3 0 2 4 0\n0 3 2 1 4 1 0.5\n0 3 1 3 4 0\n0 3 3 0 4 0\n0 3 2 0 5 0\n0 3 1 2 5 0\n0 3 3 1 5 0\n0 3 0 3 5 0\n7\n";
  const auto ascii = read_text(header + body);
  if (!ascii) FAIL(ascii.error().message);
  check_octahedron(ascii->report);

  // The same in binary big-endian, doubles and int16 indices.
  std::string be = "ply\r\nformat binary_big_endian 1.0\r\nelement vertex 6\r\nproperty double x\r\nproperty double y\r\n"
                   "property double z\r\nelement face 8\r\nproperty list uchar short vertex_indices\r\nend_header\r\n";
  auto put = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const char*>(p);
    for (std::size_t i = 0; i < n; ++i) be += b[n - 1 - i];
  };
  const double pts[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& p : pts)
    for (const double x : p) put(&x, 8);
  const std::int16_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& f : faces) {
    be += '\3';
    for (const std::int16_t i : f) put(&i, 2);
  }
  const auto binary = read_text(be);
  REQUIRE(binary.has_value());
  CHECK(binary->report.binary);
  check_octahedron(binary->report);
}

TEST_CASE("refusals carry the right code and say where", "[core][read_mesh]") {
  check_refusal(read_text(""), ErrorCode::empty_input);
  check_refusal(read_text("hello world\nthis is text\n"), ErrorCode::unknown_format);
  check_refusal(read_text(std::string(200, '\x01')), ErrorCode::unknown_format);
  // What people upload instead is named by its magic bytes, with what is read.
  std::string glb = "glTF";
  glb += std::string("\x02\0\0\0", 4) + std::string(300, '\0');
  check_refusal(read_text(glb), ErrorCode::unknown_format, "binary glTF (.glb)");
  check_refusal(read_text(std::string("PK\x03\x04", 4) + std::string(300, '\x07')), ErrorCode::unknown_format,
                ".3mf");
  check_refusal(read_text(std::string("\x1f\x8b\x08\0", 4) + std::string(300, '\x01')), ErrorCode::unknown_format,
                "it reads OFF, OBJ, PLY and STL");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), ErrorCode::parse_error, "line 4: expected 3 coordinates");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"), ErrorCode::parse_error, "line 4");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"), ErrorCode::non_finite_coordinates, "line 4");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 1e999\n0 1 0\n3 0 1 2\n"), ErrorCode::non_finite_coordinates);
  // A coordinate too long to tell over- from underflow is called out of range, not "not finite".
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 0." + std::string(400, '0') + "1\n0 1 0\n3 0 1 2\n"),
                ErrorCode::non_finite_coordinates, "is out of the range of a double");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 1e200\n0 1 0\n3 0 1 2\n"), ErrorCode::non_finite_coordinates, "1e50");
  // Below the cap, a surface's area (squared lengths squared) stays finite:
  // at 1e78 it overflowed and the mesh was called zero-area.
  check_refusal(read_text("OFF\n4 4 0\n0 0 0\n1e78 0 0\n0 1e78 0\n0 0 1e78\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                ErrorCode::non_finite_coordinates, "1e50");
  const auto big = read_text("OFF\n4 4 0\n0 0 0\n1e49 0 0\n0 1e49 0\n0 0 1e49\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  REQUIRE(big);
  CHECK(std::isfinite(big->report.area));
  CHECK(big->report.area > 1e97);
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), ErrorCode::index_out_of_range, "line 6");
  check_refusal(read_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), ErrorCode::too_few_faces);
  check_refusal(read_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), ErrorCode::parse_error, "end of file");
  check_refusal(read_text("OFF\n4000000000 2 0\n"), ErrorCode::mesh_too_large);
  check_refusal(read_text("OFF\n1000000 2000000 0\n0 0 0\n"), ErrorCode::parse_error, "remaining bytes");
  check_refusal(read_text("OFF\n4 4 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 2 3\n3 0 2 3\n3 0 1 3\n"), ErrorCode::zero_area);
  check_refusal(read_text("v 0 0 0\nv 1 0 0\nf 1 2 3\n"), ErrorCode::index_out_of_range, "line 3");
  check_refusal(read_text("v 0 0 0\nv 1 0 0\nf 1 2 0\n"), ErrorCode::index_out_of_range);
  check_refusal(read_text("v 0 0 0\nv 1 0 0\nv 0 inf 0\n"), ErrorCode::non_finite_coordinates, "line 3");
  check_refusal(read_text("ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nend_header\n"), ErrorCode::mesh_too_large);
  check_refusal(read_text("ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"),
                ErrorCode::parse_error, "can hold");
  check_refusal(read_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n3\n"), ErrorCode::parse_error, "x, y or z");
  check_refusal(read_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), ErrorCode::parse_error, "end_header");
  check_refusal(read_text("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\n"), ErrorCode::parse_error, "expected 3 coordinates");
  std::string short_stl(84, '\0');
  short_stl[80] = 10;  // 10 triangles declared, none present
  check_refusal(read_text(short_stl, MeshFormat::stl), ErrorCode::parse_error, "declares 10 triangles");
  topomatch::ReadOptions small;
  small.max_bytes = 10;
  check_refusal(read_text(octahedron_off, std::nullopt, small), ErrorCode::input_too_large);
  small = {};
  small.max_vertices = 5;
  check_refusal(read_text(octahedron_off, std::nullopt, small), ErrorCode::mesh_too_large, "6 vertices");
  small = {};
  small.max_faces = 7;
  check_refusal(read_text(octahedron_off, std::nullopt, small), ErrorCode::mesh_too_large, "8 faces");
}

TEST_CASE("repairs: duplicated vertices are merged", "[core][read_mesh]") {
  // The octahedron with vertex 0 listed twice and the second copy used by half its faces.
  const std::string off =
      "OFF\n7 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n1 0 0\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 6 4\n3 2 6 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  const auto result = read_text(off);
  REQUIRE(result.has_value());
  CHECK(result->report.duplicate_vertices_merged == 1);
  check_octahedron(result->report);
}

TEST_CASE("repairs: isolated vertices, duplicate and degenerate faces are dropped", "[core][read_mesh]") {
  const std::string off =
      "OFF\n8 11 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n5 5 5\n0.5 0.5 0\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n"
      "3 4 2 0\n3 0 0 4\n3 0 7 2\n";
  const auto result = read_text(off);
  REQUIRE(result.has_value());
  const auto& r = result->report;
  CHECK(r.duplicate_faces_removed == 1);
  CHECK(r.degenerate_faces_removed == 2);  // a repeated corner, and three collinear points
  CHECK(r.isolated_vertices_removed == 2);
  check_octahedron(r);
}

TEST_CASE("repairs: a flipped face is reoriented", "[core][read_mesh]") {
  std::string off(octahedron_off);
  off.replace(off.find("3 1 3 4"), 7, "3 3 1 4");
  const auto result = read_text(off);
  REQUIRE(result.has_value());
  CHECK(result->report.reoriented);
  check_octahedron(result->report);
}

TEST_CASE("repairs: an inside-out mesh is turned outward", "[core][read_mesh]") {
  std::string obj = topomatch::mesh_bytes(icosahedron(), MeshFormat::obj);
  std::string flipped;
  std::size_t pos = 0;
  while (pos < obj.size()) {
    const std::size_t end = obj.find('\n', pos);
    std::string line = obj.substr(pos, end - pos);
    pos = end + 1;
    if (line.starts_with("f ")) {
      int a = 0, b = 0, c = 0;
      std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
      line = "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b);
    }
    flipped += line + "\n";
  }
  const auto result = read_text(flipped);
  REQUIRE(result.has_value());
  CHECK(result->report.reoriented);
  CHECK(CGAL::Polygon_mesh_processing::is_outward_oriented(result->mesh));
}

TEST_CASE("repairs: two components keep the larger by area", "[core][read_mesh]") {
  // Octahedron (area 4*sqrt(3)) plus a tetrahedron far away, smaller.
  const std::string off =
      "OFF\n10 12 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
      "10 10 10\n10.1 10 10\n10 10.1 10\n10 10 10.1\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n"
      "3 6 8 7\n3 6 7 9\n3 6 9 8\n3 7 8 9\n";
  topomatch::ReadOptions largest;
  largest.wrap_parts = false;
  const auto result = read_text(off, std::nullopt, largest);
  REQUIRE(result.has_value());
  CHECK(result->report.components_dropped == 1);
  CHECK(result->report.dropped_area == Approx(0.01 * (1.5 + std::sqrt(3.0) / 2)));
  check_octahedron(result->report);
  topomatch::ReadOptions strict;
  strict.keep_largest_component = false;
  check_refusal(read_text(off, std::nullopt, strict), ErrorCode::unrepairable_mesh, "2 connected components");
}

TEST_CASE("repairs: a non-manifold vertex is split", "[core][read_mesh]") {
  // Two octahedra touching at one vertex (x = 1): split, then the larger is kept.
  const std::string off =
      "OFF\n11 16 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
      "2.5 0 0\n1.75 0.75 0\n1.75 -0.75 0\n1.75 0 0.75\n1.75 0 -0.75\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n"
      "3 6 7 9\n3 7 0 9\n3 0 8 9\n3 8 6 9\n3 7 6 10\n3 0 7 10\n3 8 0 10\n3 6 8 10\n";
  topomatch::ReadOptions largest;
  largest.wrap_parts = false;
  const auto result = read_text(off, std::nullopt, largest);
  REQUIRE(result.has_value());
  CHECK(result->report.non_manifold_vertices_split == 1);
  CHECK(result->report.components_dropped == 1);
  check_octahedron(result->report);
}

TEST_CASE("an open mesh reports its boundary loops", "[core][read_mesh]") {
  // The octahedron without its two faces at the bottom-front: one hole.
  const std::string off =
      "OFF\n6 6 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
      "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n";
  const auto result = read_text(off);
  REQUIRE(result.has_value());
  CHECK(result->report.boundary_loops == 1);
  CHECK(result->report.genus == 0);
  CHECK(result->report.faces == 6);
}

TEST_CASE("read_mesh_file uses the extension and reports io errors", "[core][read_mesh]") {
  topomatch::testing::TempDir dir;
  topomatch::testing::write_file(dir / "octa.off", octahedron_off);
  const auto ok = topomatch::read_mesh_file(dir / "octa.off");
  REQUIRE(ok.has_value());
  check_octahedron(ok->report);
  const auto missing = topomatch::read_mesh_file(dir / "none.off");
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == ErrorCode::io_error);
  const auto directory = topomatch::read_mesh_file(dir.path());
  REQUIRE_FALSE(directory.has_value());
  CHECK(directory.error().code == ErrorCode::io_error);
  topomatch::testing::write_file(dir / "empty.obj", "");
  const auto empty = topomatch::read_mesh_file(dir / "empty.obj");
  REQUIRE_FALSE(empty.has_value());
  CHECK(empty.error().code == ErrorCode::empty_input);
}

TEST_CASE("every mesh in the shared data reads as one closed component", "[core][read_mesh][data]") {
  const auto data = topomatch::testing::shared_data_or_skip("reading every evaluation mesh");
  if (!data) return;
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(*data)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".off") continue;
    INFO(entry.path().string());
    const auto result = topomatch::read_mesh_file(entry.path());
    if (!result) FAIL(topomatch::to_string(result.error().code) << ": " << result.error().message);
    CHECK(result->report.components_dropped == 0);
    CHECK(result->report.vertices > 4000);
    ++count;
  }
  CHECK(count >= 200);
}

TEST_CASE("simplify_above: a larger mesh is simplified before repair, and the report says so", "[core][read_mesh]") {
  // A closed UV sphere of quads (poles as triangle fans): 40 x 80 + 2 vertices.
  constexpr int rings = 40, segments = 80;
  std::string off = "OFF\n" + std::to_string((rings - 1) * segments + 2) + " " +
                    std::to_string((rings - 2) * segments + 2 * segments) + " 0\n";
  constexpr double pi = 3.14159265358979323846;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double t = pi * i / rings, p = 2 * pi * j / segments;
      off += std::to_string(std::sin(t) * std::cos(p)) + " " + std::to_string(std::sin(t) * std::sin(p)) + " " +
             std::to_string(std::cos(t)) + "\n";
    }
  off += "0 0 1\n0 0 -1\n";
  const int north = (rings - 1) * segments, south = north + 1;
  const auto at = [&](int i, int j) { return std::to_string((i - 1) * segments + (j % segments)); };
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j)
      off += "4 " + at(i, j) + " " + at(i + 1, j) + " " + at(i + 1, j + 1) + " " + at(i, j + 1) + "\n";
  for (int j = 0; j < segments; ++j) {
    off += "3 " + std::to_string(north) + " " + at(1, j) + " " + at(1, j + 1) + "\n";
    off += "3 " + std::to_string(south) + " " + at(rings - 1, j + 1) + " " + at(rings - 1, j) + "\n";
  }
  const auto whole = topomatch::read_mesh(as_bytes(off), MeshFormat::off);
  REQUIRE(whole);
  REQUIRE(whole->report.vertices == 3122);
  CHECK(whole->report.warnings.empty());

  topomatch::ReadOptions options;
  options.simplify_above = 500;
  const auto fewer = topomatch::read_mesh(as_bytes(off), MeshFormat::off, options);
  REQUIRE(fewer);
  const auto& r = fewer->report;
  CHECK(r.input_vertices == 3122);
  CHECK(r.vertices <= 500);
  CHECK(r.vertices >= 450);
  CHECK(r.genus == 0);
  CHECK(r.boundary_loops == 0);
  CHECK(r.area == Approx(whole->report.area).epsilon(0.05));
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("simplified from 3122 to " + std::to_string(r.vertices) + " vertices") == 0);
  // At or under the limit nothing changes.
  options.simplify_above = 3122;
  const auto same = topomatch::read_mesh(as_bytes(off), MeshFormat::off, options);
  REQUIRE(same);
  CHECK(same->report.vertices == 3122);
  CHECK(same->report.warnings.empty());
}

TEST_CASE("binary data of the wrong length says what it would be as an STL", "[core][read_mesh]") {
  std::string stl(84, '\0');
  const std::uint32_t count = 2;
  std::memcpy(stl.data() + 80, &count, 4);
  stl += std::string(50, '\0');  // one triangle of the two declared: cut off
  const auto r = topomatch::read_mesh(as_bytes(stl), std::nullopt);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == ErrorCode::unknown_format);
  CHECK(r.error().message.find("declares 2 triangles, which take 184 bytes, and it has 134") != std::string::npos);
}

TEST_CASE("read_mesh: every text parser checks the CPU budget while it reads, so a spent budget stops a long file",
          "[core][mesh][budget]") {
  // 70,000 faces, past the 65,536 items between two checks, and a malformed
  // last one: a parser that read to the end without a check would refuse the
  // file as a parse error. The budget is cancelled (its client gone), so the
  // first check refuses.
  constexpr int faces = 70'000;
  std::string off = "OFF\n3 " + std::to_string(faces) + " 0\n0 0 0\n1 0 0\n0 1 0\n";
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face " + std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n";
  std::string stl = "solid many\n";
  for (int i = 0; i + 1 < faces; ++i) {
    off += "3 0 1 2\n";
    obj += "f 1 2 3\n";
    ply += "3 0 1 2\n";
    stl += "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  }
  off += "3 0 1 x\n";
  obj += "f 1 2 x\n";
  ply += "3 0 1 x\n";
  stl += "facet bogus\nendsolid many\n";
  // Without a budget, each is refused for its last face.
  for (const std::string* text : {&off, &obj, &ply, &stl}) CHECK(read_text(*text).error().code == ErrorCode::parse_error);
  const std::atomic<bool> gone{true};
  topomatch::CpuBudget budget(std::chrono::milliseconds(0));
  budget.cancel_on(&gone);
  topomatch::ReadOptions options;
  options.budget = &budget;
  for (const auto& [text, format] : {std::pair{&off, MeshFormat::off}, std::pair{&obj, MeshFormat::obj},
                                     std::pair{&ply, MeshFormat::ply}, std::pair{&stl, MeshFormat::stl}}) {
    INFO(topomatch::to_string(format));
    const auto read = read_text(*text, format, options);
    REQUIRE_FALSE(read);
    CHECK(read.error().code == ErrorCode::budget_exceeded);
    CHECK(read.error().message.find("parsing") != std::string::npos);
  }
}
