// A generated shape straight to a file, for callers without CGAL (the
// `generate` command, the demo, tests of the other layers).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/shapes/shape_options.hpp"

#include <filesystem>

namespace topomatch {

/// Writes the generated mesh to `path` (format from its extension) and returns
/// what is known about it. Errors as generate_shape, plus io_error.
Expected<ShapeTruth> write_generated_shape(const ShapeOptions& options, const std::filesystem::path& path);

}  // namespace topomatch
