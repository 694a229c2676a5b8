#include "topomatch/mesh/display_mesh.hpp"

#include "topomatch/mesh/read_mesh.hpp"

#include <meshoptimizer.h>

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
    const std::size_t faces = indices.size() / 3;
    if (n > max_vertices) {
      // On a closed surface each collapse removes one vertex and two faces.
      const std::size_t removed = n - max_vertices;
      const std::size_t target_faces = faces > 2 * removed + 4 ? faces - 2 * removed : 4;
      std::vector<unsigned int> simplified(indices.size());
      // An error bound of 1 (the whole extent) lets the face target decide alone.
      const std::size_t count = meshopt_simplify(simplified.data(), indices.data(), indices.size(), positions.data(),
                                                 n, 3 * sizeof(float), 3 * target_faces, 1.0f, 0, nullptr);
      simplified.resize(count);
      indices = std::move(simplified);
    }

    DisplayMesh out;
    out.source_vertices = n;
    out.source_faces = faces;
    std::vector<std::int64_t> index_of(n, -1);
    out.triangles.reserve(indices.size() / 3);
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
      std::array<std::uint32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        const unsigned int v = indices[i + k];
        if (index_of[v] < 0) {
          index_of[v] = static_cast<std::int64_t>(out.positions.size());
          out.positions.push_back({positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]});
        }
        t[k] = static_cast<std::uint32_t>(index_of[v]);
      }
      out.triangles.push_back(t);
    }
    if (out.triangles.empty()) return make_error(ErrorCode::descriptor_failed, "the display mesh has no face");
    return out;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("display mesh failed: ") + e.what());
  }
}

Expected<DisplayMesh> display_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                                   const ReadOptions& read, std::size_t max_vertices) {
  auto loaded = read_mesh(bytes, format, read);
  if (!loaded) return std::unexpected(loaded.error());
  return display_mesh(loaded->mesh, max_vertices);
}

}  // namespace topomatch
