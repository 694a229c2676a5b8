// The web page's files (web/ and the three.js modules it imports), embedded
// in the executable at build time by web/embed_assets.py, so that the binary
// and the Docker image serve the page with nothing installed beside them.
#pragma once

#include "topomatch/api/static_assets.hpp"

#include <span>

namespace topomatch::cli {

/// Every file of the page, "/" (index.html) first.
std::span<const api::StaticAsset> web_assets() noexcept;

}  // namespace topomatch::cli
