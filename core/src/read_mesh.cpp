#include "topomatch/check_mesh.hpp"
#include "topomatch/read_mesh.hpp"
#include "not_implemented.hpp"

namespace topomatch {
Expected<LoadedMesh> read_mesh(std::span<const std::byte>, std::optional<MeshFormat>, const ReadOptions&) { TOPOMATCH_TODO_IMPL("read_mesh"); }
Expected<LoadedMesh> read_mesh_file(const std::filesystem::path&, const ReadOptions&) { TOPOMATCH_TODO_IMPL("read_mesh_file"); }
Expected<MeshReport> check_mesh(std::span<const std::byte>, std::optional<MeshFormat>, const ReadOptions&) { TOPOMATCH_TODO_IMPL("check_mesh"); }
Expected<MeshReport> check_mesh_file(const std::filesystem::path&, const ReadOptions&) { TOPOMATCH_TODO_IMPL("check_mesh_file"); }
}  // namespace topomatch
