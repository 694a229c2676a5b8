// The one way topomatch writes a whole file.
#pragma once

#include "topomatch/base/error.hpp"

#include <filesystem>
#include <string_view>

namespace topomatch {

/// Replaces the file at `path` with `bytes`: written to a temporary file in
/// the same folder, then renamed over `path`, so that a reader (or a run
/// killed half-way) sees the old file or the whole new one, never a part.
/// Errors: io_error naming what failed.
Expected<void> write_file(const std::filesystem::path& path, std::string_view bytes);

}  // namespace topomatch
