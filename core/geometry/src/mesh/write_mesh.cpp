// Mesh output: OFF and OBJ in ASCII, PLY and STL in ASCII or binary little-endian.
// Coordinates are written with the shortest round-trip representation
// (std::to_chars) so that writing and reading back gives the same doubles.
#include "topomatch/mesh/write_mesh.hpp"

#include "topomatch/base/write_file.hpp"
#include "topomatch/mesh/mesh.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace topomatch {
namespace {

static_assert(std::endian::native == std::endian::little,
              "binary writers assume a little-endian host");

void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_unsigned(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_point(std::string& out, const Point3& p) {
  append_double(out, p.x());
  out += ' ';
  append_double(out, p.y());
  out += ' ';
  append_double(out, p.z());
}

template <class T>
void append_binary(std::string& out, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out.append(raw, sizeof(T));
}

/// Dense 0-based numbering of the vertices (a Surface_mesh may have removed
/// elements, so its indices are not necessarily contiguous).
struct DenseMesh {
  std::vector<Point3> points;
  std::vector<std::vector<std::uint32_t>> faces;
};

DenseMesh dense_mesh(const Mesh& mesh) {
  DenseMesh dense;
  dense.points.reserve(mesh.number_of_vertices());
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  index.reserve(mesh.number_of_vertices());
  for (const VertexIndex v : mesh.vertices()) {
    index.emplace(static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(dense.points.size()));
    dense.points.push_back(mesh.point(v));
  }
  dense.faces.reserve(mesh.number_of_faces());
  for (const FaceIndex f : mesh.faces()) {
    std::vector<std::uint32_t> polygon;
    for (const VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      polygon.push_back(index.at(static_cast<std::uint32_t>(v)));
    dense.faces.push_back(std::move(polygon));
  }
  return dense;
}

/// The body OFF and ASCII PLY share: one point per line, then each face as its
/// corner count followed by 0-based indices.
void append_points_and_counted_faces(std::string& out, const DenseMesh& m) {
  for (const Point3& p : m.points) {
    append_point(out, p);
    out += '\n';
  }
  for (const auto& f : m.faces) {
    append_unsigned(out, f.size());
    for (const std::uint32_t i : f) {
      out += ' ';
      append_unsigned(out, i);
    }
    out += '\n';
  }
}

std::string off_bytes(const DenseMesh& m) {
  std::string out = "OFF\n";
  append_unsigned(out, m.points.size());
  out += ' ';
  append_unsigned(out, m.faces.size());
  out += " 0\n";
  append_points_and_counted_faces(out, m);
  return out;
}

std::string obj_bytes(const DenseMesh& m) {
  std::string out;
  for (const Point3& p : m.points) {
    out += "v ";
    append_point(out, p);
    out += '\n';
  }
  for (const auto& f : m.faces) {
    out += 'f';
    for (const std::uint32_t i : f) {
      out += ' ';
      append_unsigned(out, std::uint64_t{i} + 1);
    }
    out += '\n';
  }
  return out;
}

std::string ply_bytes(const DenseMesh& m, bool binary) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by topomatch\nelement vertex ";
  append_unsigned(out, m.points.size());
  out += binary ? "\nproperty float x\nproperty float y\nproperty float z\n"
                : "\nproperty double x\nproperty double y\nproperty double z\n";
  out += "element face ";
  append_unsigned(out, m.faces.size());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  if (binary) {
    for (const Point3& p : m.points) {
      append_binary(out, static_cast<float>(p.x()));
      append_binary(out, static_cast<float>(p.y()));
      append_binary(out, static_cast<float>(p.z()));
    }
    for (const auto& f : m.faces) {
      append_binary(out, static_cast<std::uint8_t>(f.size()));
      for (const std::uint32_t i : f) append_binary(out, static_cast<std::int32_t>(i));
    }
    return out;
  }
  append_points_and_counted_faces(out, m);
  return out;
}

/// STL holds triangles only: polygons are written as fans.
std::vector<std::array<std::uint32_t, 3>> fan_triangles(const DenseMesh& m) {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(m.faces.size());
  for (const auto& f : m.faces)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) triangles.push_back({f[0], f[k], f[k + 1]});
  return triangles;
}

Vector3 unit_normal(const Point3& a, const Point3& b, const Point3& c) {
  const Vector3 n = CGAL::cross_product(b - a, c - a);
  const double length = std::sqrt(n.squared_length());
  return length > 0.0 ? n / length : Vector3(0, 0, 0);
}

std::string stl_bytes(const DenseMesh& m, bool binary) {
  const auto triangles = fan_triangles(m);
  std::string out;
  if (binary) {
    std::string header = "binary STL written by topomatch";
    header.resize(80, ' ');
    out += header;
    append_binary(out, static_cast<std::uint32_t>(triangles.size()));
    for (const auto& t : triangles) {
      const Point3& a = m.points[t[0]];
      const Point3& b = m.points[t[1]];
      const Point3& c = m.points[t[2]];
      const Vector3 n = unit_normal(a, b, c);
      for (const double x : {n.x(), n.y(), n.z()}) append_binary(out, static_cast<float>(x));
      for (const Point3* p : {&a, &b, &c})
        for (const double x : {p->x(), p->y(), p->z()}) append_binary(out, static_cast<float>(x));
      append_binary(out, std::uint16_t{0});
    }
    return out;
  }
  out = "solid topomatch\n";
  for (const auto& t : triangles) {
    const Point3& a = m.points[t[0]];
    const Point3& b = m.points[t[1]];
    const Point3& c = m.points[t[2]];
    const Vector3 n = unit_normal(a, b, c);
    out += "  facet normal ";
    append_point(out, Point3(n.x(), n.y(), n.z()));
    out += "\n    outer loop\n";
    for (const Point3* p : {&a, &b, &c}) {
      out += "      vertex ";
      append_point(out, *p);
      out += '\n';
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid topomatch\n";
  return out;
}

}  // namespace

std::string mesh_bytes(const Mesh& mesh, MeshFormat format, bool binary) {
  const DenseMesh dense = dense_mesh(mesh);
  switch (format) {
    case MeshFormat::off: return off_bytes(dense);
    case MeshFormat::obj: return obj_bytes(dense);
    case MeshFormat::ply: return ply_bytes(dense, binary);
    case MeshFormat::stl: return stl_bytes(dense, binary);
  }
  return off_bytes(dense);
}

Expected<void> write_mesh_file(const Mesh& mesh, const std::filesystem::path& path, bool binary) {
  const auto format = mesh_format_from_name(path.extension().string());
  if (!format)
    return make_error(ErrorCode::bad_parameter,
                      path.string() + ": unknown mesh extension '" + path.extension().string() +
                          "' (use .off, .obj, .ply or .stl)");
  return write_file(path, mesh_bytes(mesh, *format, binary));
}

}  // namespace topomatch
