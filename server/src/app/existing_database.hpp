// Opening a model database that must already exist (every command but ingest
// and serve, which create one when it is missing).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/index/index.hpp"
#include "topomatch/storage/store.hpp"

#include <filesystem>

namespace topomatch::cli {

/// The Store of the database file at `path`, never created. Errors: io_error
/// (no such file), those of Store::open.
Expected<storage::Store> existing_store(const std::filesystem::path& path, bool read_only);

/// The same as an Index (store, snapshot, collection options), for commands
/// that rank; with `prefilter`, the spectral prefilter too (loaded from its
/// file, or built and saved when it can be). Errors: io_error, those of
/// Index::open.
/// `search` opens with the prefilter and the diffusion graph; commands that
/// only write or list need neither.
Expected<index::Index> existing_index(const std::filesystem::path& path, bool read_only, bool prefilter = false,
                                      bool diffusion = false);

}  // namespace topomatch::cli
