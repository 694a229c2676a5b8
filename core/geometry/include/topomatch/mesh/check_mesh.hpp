// Plain-header entry for callers that want the report only (the `check` CLI,
// the server's upload validation) without including CGAL.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/mesh_report.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>

namespace topomatch {

/// read_mesh without keeping the mesh: the report, or the same refusal.
Expected<MeshReport> check_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                                const ReadOptions& options = {});
/// read_mesh_file without keeping the mesh.
Expected<MeshReport> check_mesh_file(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace topomatch
