#include "topomatch/write_mesh.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::string mesh_bytes(const Mesh&, MeshFormat, bool) { TOPOMATCH_TODO_IMPL("mesh_bytes"); }
Expected<void> write_mesh_file(const Mesh&, const std::filesystem::path&, bool) { TOPOMATCH_TODO_IMPL("write_mesh_file"); }
}  // namespace topomatch
