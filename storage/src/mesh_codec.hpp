// Internal: how stored mesh bytes are compressed (meshes.codec 'zstd').
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace topomatch::storage::detail {

/// Stored mesh bytes are zstd frames at level 3: 2.4-2.6x smaller on the
/// shared sets' 5k-vertex OFF files (docs/scaling.md).
std::string compressed(std::string_view bytes);
/// nullopt for anything that is not one whole zstd frame of known size.
std::optional<std::string> decompressed(std::string_view frame);

}  // namespace topomatch::storage::detail
