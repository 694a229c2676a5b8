// Writing meshes back out (generator output, test fixtures, CLI export).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"
#include "topomatch/model/mesh_report.hpp"

#include <filesystem>
#include <string>

namespace topomatch {

/// The mesh in `format` as bytes (ASCII for OFF/OBJ; `binary` picks binary
/// little-endian PLY or STL).
std::string mesh_bytes(const Mesh& mesh, MeshFormat format, bool binary = false);

/// Writes `mesh` to `path` in the format its extension names (io_error,
/// bad_parameter for an unknown extension).
Expected<void> write_mesh_file(const Mesh& mesh, const std::filesystem::path& path, bool binary = false);

}  // namespace topomatch
