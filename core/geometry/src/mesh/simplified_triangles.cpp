#include "simplified_triangles.hpp"

#include <meshoptimizer.h>

namespace topomatch {

SimplifiedTriangles simplified_triangles(std::vector<unsigned int> indices, std::span<const float> positions,
                                         std::size_t n, std::size_t max_vertices) {
  if (n > max_vertices) {
    const std::size_t faces = indices.size() / 3;
    const std::size_t removed = n - max_vertices;
    const std::size_t target_faces = faces > 2 * removed + 4 ? faces - 2 * removed : 4;
    std::vector<unsigned int> simplified(indices.size());
    const std::size_t count = meshopt_simplify(simplified.data(), indices.data(), indices.size(), positions.data(), n,
                                               3 * sizeof(float), 3 * target_faces, 1.0f, 0, nullptr);
    simplified.resize(count);
    indices = std::move(simplified);
  }
  SimplifiedTriangles out;
  std::vector<std::int64_t> index_of(n, -1);
  out.triangles.reserve(indices.size() / 3);
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const unsigned int v = indices[i + k];
      if (index_of[v] < 0) {
        index_of[v] = static_cast<std::int64_t>(out.source.size());
        out.source.push_back(v);
      }
      t[k] = static_cast<std::uint32_t>(index_of[v]);
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace topomatch
