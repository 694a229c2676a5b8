// handle_request: one HTTP request in, one response out, no I/O (the Beast
// examples' split; server/ owns sockets, threads and timeouts). Every endpoint
// of docs/api.md and every error path is reachable from a test through here.
#pragma once

#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/api/display_mesh_cache.hpp"
#include "topomatch/api/http_message.hpp"
#include "topomatch/api/metrics.hpp"
#include "topomatch/api/routes.hpp"
#include "topomatch/api/static_assets.hpp"
#include "topomatch/base/execution.hpp"
#include "topomatch/index/index.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

namespace topomatch::api {

struct ServiceOptions {
  /// Largest request body accepted (413 body_too_large above). The server
  /// enforces it while reading; the handler checks again for direct callers.
  std::uint64_t max_body_bytes = 64ull << 20;
  /// Read limits (vertex and face counts: 413 mesh_too_large) and descriptor
  /// settings for uploads. read.max_bytes is lowered to max_body_bytes.
  AnalyzeOptions analyze;
  /// Threads inside one extraction (describe()'s execution).
  Execution extraction{1};
  /// Limits of the uploads that are only searched, described or shown,
  /// never stored: the endpoints anyone may call. Below the general read
  /// limits (which stay those of admin ingest) so that one request cannot
  /// hold a worker for long: vertex and face counts as read (413
  /// mesh_too_large), the size a larger query is simplified to before its
  /// extraction (a scan of 200,000 vertices is answered like its 20,000-vertex
  /// copy: retrieval is decimation-invariant, docs/evaluation.md), and the
  /// CPU time of reading and extraction together (422 budget_exceeded; 0 =
  /// no budget). The defaults keep a query under about a second on a 2-core
  /// machine (docs/operations.md).
  std::uint64_t max_query_vertices = 250'000;
  std::uint64_t max_query_faces = 500'000;
  std::uint64_t query_simplify_vertices = 20'000;
  std::chrono::milliseconds query_cpu_budget{1000};
  /// The bearer token of the admin endpoints; nullopt or empty: admin disabled (403).
  std::optional<std::string> admin_token;
  std::uint64_t default_k = 10;   ///< results when the request has no k
  std::uint64_t max_k = 1000;     ///< largest k accepted (400 above)
  unsigned rank_threads = 1;      ///< threads per ranking; 1 because the worker pool already runs requests in parallel
  /// Vertices of a display mesh (GET /models/{id}/mesh, POST /mesh) when the
  /// request gives no max_vertices.
  std::uint64_t default_display_vertices = 20'000;
  /// Encoded display meshes of stored models kept in memory, bytes; 0: none.
  std::uint64_t display_cache_bytes = 64ull << 20;
  /// The web page's files, answered to GET at their paths; the caller owns
  /// the bytes, which must outlive the Service. Empty: no page (404).
  std::span<const StaticAsset> assets;
};

/// Which route a request targets, for the server's dispatch and metrics,
/// computed without running the handler.
struct RequestClass {
  std::string_view endpoint = "unmatched";  ///< Route::name; "static" outside /api/; or "unmatched"
  bool heavy = false;                       ///< run it on the worker pool
  bool extracts = false;                    ///< Route::extracts: the pool's slow lane
  /// An admin route: the server checks its token before reading (or
  /// continuing) the body, so that an anonymous client cannot make it read one.
  bool admin = false;
};
RequestClass classify(std::string_view method, std::string_view target);

class Service {
public:
  /// `index` must outlive the Service. Both are thread-safe.
  Service(index::Index& index, ServiceOptions options);

  /// The response to `request`. Never throws: a failure inside becomes an
  /// error response (500 internal_error for bugs).
  Response handle_request(const Request& request);

  Metrics& metrics() noexcept { return metrics_; }
  const ServiceOptions& options() const noexcept { return options_; }
  /// What /metrics reports as the worker queue depth: the server hands in
  /// its pool's own count. Unset: 0.
  void set_queue_depth(std::function<std::uint64_t()> depth) { queue_depth_ = std::move(depth); }

private:
  Response dispatch(const Request& request);

  index::Index& index_;
  ServiceOptions options_;
  Metrics metrics_;
  DisplayMeshCache display_cache_;
  std::function<std::uint64_t()> queue_depth_;
};

}  // namespace topomatch::api
