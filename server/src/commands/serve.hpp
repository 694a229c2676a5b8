// `topomatch serve`: the HTTP/JSON retrieval service. Wires the model index,
// the api Service, the worker pool and the Beast listener.
#pragma once

#include "http/serve_config.hpp"
#include "topomatch/api/service.hpp"
#include "topomatch/index/prefilter.hpp"

#include <chrono>
#include <filesystem>

namespace topomatch::cli {

struct ServeArgs {
  std::filesystem::path db;
  std::filesystem::path admin_token_file;  ///< empty: admin endpoints disabled
  /// Create the database when it is missing; without it a missing one is
  /// refused (a mistyped --db would otherwise serve an empty new one).
  bool create = false;
  http::ServeConfig config;
  api::ServiceOptions service;
  index::PrefilterOptions prefilter;
  /// How often the snapshot follows what other processes changed in the
  /// database (Index::follow); 0 = never.
  std::chrono::milliseconds follow{1000};
};

/// Serves until SIGINT or SIGTERM, then exits 0 once requests in flight are
/// answered (or the shutdown timeout passed); 1 when it cannot start.
int run_serve(ServeArgs args);

}  // namespace topomatch::cli
