// `topomatch reindex`: rebuild stored descriptors from the stored mesh bytes
// after the descriptor format or options changed, without re-uploading.
#pragma once

#include "topomatch/model/descriptor.hpp"

#include <filesystem>

namespace topomatch::cli {

struct ReindexArgs {
  std::filesystem::path db;
  unsigned jobs = 2;
  bool force = false;  ///< rebuild every model, not only those of an older format or other options
  bool quiet = false;  ///< no progress line
  DescriptorOptions descriptor;
};

/// Prints "rebuilt\tID", "skipped\tID\tWHY" or "failed\tID" per model (the
/// reason of a failure on stderr) and a summary; 0 when nothing failed.
int run_reindex(const ReindexArgs& args);

}  // namespace topomatch::cli
