// The route table of the HTTP API: one row per (method, path pattern). The
// handler dispatches on it, the server asks it which requests go to the
// worker pool, and a test checks docs/openapi.yaml against it.
#pragma once

#include "topomatch/base/error.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace topomatch::api {

enum class RouteId {
  search,
  similar,
  describe,
  mesh,
  list_models,
  labels,
  get_model,
  model_mesh,
  admin_ingest,
  admin_remove,
  healthz,
  metrics
};

struct Route {
  RouteId id;
  std::string_view method;   ///< "GET", "POST", "DELETE"
  std::string_view pattern;  ///< full path; "{id}" stands for one path segment
  std::string_view name;     ///< the `endpoint` label in /metrics
  bool heavy;                ///< CPU-bound (extraction or ranking): runs on the worker pool
  /// Reads a mesh (an upload's extraction, a stored mesh's display copy):
  /// tens of ms to seconds, where a ranking by stored id takes about one.
  /// Such jobs may not fill every worker (WorkerPool's slow lane).
  bool extracts;
};

/// Every route, in the order docs/api.md lists them.
std::span<const Route> routes() noexcept;

struct RouteMatch {
  const Route* route = nullptr;
  std::optional<std::string> id;  ///< the "{id}" segment, when the pattern has one
};

/// The route for `method` and the decoded `path`. Errors: not_found when no
/// pattern matches the path; method_not_allowed when patterns match but none
/// for this method (the message lists the allowed ones; see allowed_methods).
/// HEAD matches the GET routes: the caller sends the answer without its body.
Expected<RouteMatch> match_route(std::string_view method, std::string_view path);

/// The methods some route accepts for `path`, comma-separated ("GET, HEAD, POST"), for
/// the Allow header of a 405; empty when no route matches the path.
std::string allowed_methods(std::string_view path);

}  // namespace topomatch::api
