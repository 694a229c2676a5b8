// handle_request: one HTTP request in, one response out, no I/O (the Beast
// examples' split; server/ owns sockets, threads and timeouts). Every endpoint
// of docs/api.md and every error path is reachable from a test through here.
#pragma once

#include "topomatch/analyze.hpp"
#include "topomatch/api/http_message.hpp"
#include "topomatch/api/metrics.hpp"
#include "topomatch/api/routes.hpp"
#include "topomatch/storage/snapshot.hpp"
#include "topomatch/storage/store.hpp"

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace topomatch::api {

struct ServiceOptions {
  /// Largest request body accepted (413 body_too_large above). The server
  /// enforces it while reading; the handler checks again for direct callers.
  std::uint64_t max_body_bytes = 64ull << 20;
  /// Read limits (vertex and face counts: 413 mesh_too_large) and descriptor
  /// settings for uploads. read.max_bytes is lowered to max_body_bytes.
  AnalyzeOptions analyze;
  /// The bearer token of the admin endpoints; nullopt or empty: admin disabled (403).
  std::optional<std::string> admin_token;
  std::uint64_t default_k = 10;   ///< results when the request has no k
  std::uint64_t max_k = 1000;     ///< largest k accepted (400 above)
  unsigned rank_threads = 1;      ///< threads per ranking; 1 because the worker pool already runs requests in parallel
};

/// Which route a request targets, for the server's dispatch and metrics,
/// computed without running the handler.
struct RequestClass {
  std::string_view endpoint = "unmatched";  ///< Route::name, or "unmatched"
  bool heavy = false;                       ///< run it on the worker pool
};
RequestClass classify(std::string_view method, std::string_view target);

class Service {
public:
  /// `store` and `snapshot` must outlive the Service; `snapshot` must hold the
  /// store's models (Snapshot::load). Both are thread-safe, and so is Service.
  Service(storage::Store& store, storage::Snapshot& snapshot, ServiceOptions options);

  /// The response to `request`. Never throws: a failure inside becomes an
  /// error response (500 internal_error for bugs).
  Response handle_request(const Request& request);

  Metrics& metrics() noexcept { return metrics_; }
  const ServiceOptions& options() const noexcept { return options_; }
  /// The worker queue depth that /metrics reports; the server keeps it current.
  std::atomic<std::uint64_t>& queue_depth() noexcept { return queue_depth_; }

private:
  Response dispatch(const Request& request);

  storage::Store& store_;
  storage::Snapshot& snapshot_;
  ServiceOptions options_;
  Metrics metrics_;
  std::atomic<std::uint64_t> queue_depth_{0};
  /// Held across store put + snapshot insert and store remove + snapshot erase,
  /// so that the snapshot always holds exactly the stored models (docs/storage.md).
  /// Writes are rare and SQLite serializes them anyway; searches never take it.
  std::mutex write_mutex_;
};

}  // namespace topomatch::api
