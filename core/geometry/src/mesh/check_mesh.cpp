#include "topomatch/mesh/check_mesh.hpp"

#include "topomatch/mesh/read_mesh.hpp"

namespace topomatch {

Expected<MeshReport> check_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                                const ReadOptions& options) {
  auto loaded = read_mesh(bytes, format, options);
  if (!loaded) return std::unexpected(loaded.error());
  return std::move(loaded->report);
}

Expected<MeshReport> check_mesh_file(const std::filesystem::path& path, const ReadOptions& options) {
  auto loaded = read_mesh_file(path, options);
  if (!loaded) return std::unexpected(loaded.error());
  return std::move(loaded->report);
}

}  // namespace topomatch
