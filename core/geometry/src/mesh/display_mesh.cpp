#include "topomatch/mesh/display_mesh.hpp"

#include "topomatch/mesh/read_mesh.hpp"

#include "simplified_triangles.hpp"

#include <algorithm>
#include <exception>
#include <string>

namespace topomatch {

Expected<DisplayMesh> display_mesh(const Mesh& mesh, std::size_t max_vertices) {
  try {
    max_vertices = std::max<std::size_t>(max_vertices, 4);
    const std::size_t n = mesh.number_of_vertices();
    std::vector<float> positions(3 * n);
    for (const auto v : mesh.vertices()) {
      const Point3& p = mesh.point(v);
      for (int k = 0; k < 3; ++k) positions[3 * v.idx() + k] = static_cast<float>(p[k]);
    }
    std::vector<unsigned int> indices;
    indices.reserve(3 * mesh.number_of_faces());
    for (const auto f : mesh.faces()) {
      const auto h = mesh.halfedge(f);
      for (const auto v : {mesh.source(h), mesh.target(h), mesh.target(mesh.next(h))}) {
        indices.push_back(static_cast<unsigned int>(v.idx()));
      }
    }
    DisplayMesh out;
    out.source_vertices = n;
    out.source_faces = indices.size() / 3;
    SimplifiedTriangles kept = simplified_triangles(std::move(indices), positions, n, max_vertices);
    out.triangles = std::move(kept.triangles);
    out.positions.reserve(kept.source.size());
    for (const std::uint32_t v : kept.source) out.positions.push_back({positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]});
    if (out.triangles.empty()) return make_error(ErrorCode::descriptor_failed, "the display mesh has no face");
    return out;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("display mesh failed: ") + e.what());
  }
}

Expected<DisplayMesh> display_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                                   const ReadOptions& read, std::size_t max_vertices) {
  // The page draws the model as it is, every part of it: not the wrap the
  // descriptors are computed on, nor its largest part alone.
  ReadOptions whole = read;
  whole.keep_parts = true;
  auto loaded = read_mesh(bytes, format, whole);
  if (!loaded) return std::unexpected(loaded.error());
  auto out = display_mesh(loaded->mesh, max_vertices);
  // The source is the file as sent, not the copy a query's limit simplified.
  if (out) {
    out->source_vertices = loaded->report.input_vertices;
    out->source_faces = loaded->report.input_faces;
  }
  return out;
}

}  // namespace topomatch
