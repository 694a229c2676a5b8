// The descriptor's points on their mesh, as a file a viewer opens: what
// `topomatch describe --export` writes. Plain header (no CGAL), so that the
// CLI need not walk a CGAL mesh itself.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <filesystem>

namespace topomatch {

/// Writes `out` as an ASCII PLY point set of every vertex of the mesh file
/// `mesh_path`, read with `read` (the same file and options `descriptor` was
/// computed from, so that its vertex indices refer to these vertices): grey,
/// local maximum points red (230 30 30), saddles blue (30 60 230).
/// Errors: those of read_mesh_file; internal_error when a point's vertex index
/// is outside the mesh (another mesh or options); io_error when `out` cannot
/// be written.
Expected<void> write_points_ply(const std::filesystem::path& mesh_path, const ReadOptions& read,
                                const Descriptor& descriptor, const std::filesystem::path& out);

}  // namespace topomatch
