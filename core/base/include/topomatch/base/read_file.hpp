// The one way topomatch reads a whole file into memory.
#pragma once

#include "topomatch/base/error.hpp"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

namespace topomatch {

/// The bytes of the regular file at `path`. Errors: io_error (missing, a
/// directory, unreadable, shorter than its size said), input_too_large when
/// the file holds more than `max_bytes` bytes (checked before reading it).
Expected<std::string> read_file(const std::filesystem::path& path,
                                std::uint64_t max_bytes = std::numeric_limits<std::uint64_t>::max());

}  // namespace topomatch
