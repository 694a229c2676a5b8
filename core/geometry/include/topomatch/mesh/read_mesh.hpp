// Mesh input: bytes or a file in any supported format to a clean,
// validated triangle mesh, or a typed refusal. Safe on untrusted input: every
// failure is an Error, nothing throws or aborts.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/model/mesh_report.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>

namespace topomatch {

struct LoadedMesh {
  Mesh mesh;          ///< triangles only, one component, manifold, consistently oriented
  MeshReport report;
};

/// Parses `bytes` as `format` (sniffed from the content when nullopt, or when the
/// declared format does not match the content), repairs it and validates it.
/// Errors: empty_input, unknown_format, parse_error (with line or byte offset),
/// non_finite_coordinates, index_out_of_range, too_few_faces, zero_area,
/// mesh_too_large, input_too_large, unrepairable_mesh.
Expected<LoadedMesh> read_mesh(std::span<const std::byte> bytes, std::optional<MeshFormat> format,
                               const ReadOptions& options = {});

/// Reads the file at `path`; the extension is the format hint. Adds io_error.
Expected<LoadedMesh> read_mesh_file(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace topomatch
