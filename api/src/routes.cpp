#include "topomatch/api/routes.hpp"

#include "topomatch/api/http_message.hpp"

#include <array>

namespace topomatch::api {

namespace {
constexpr std::array<Route, 12> route_table{{
    {RouteId::search, "POST", "/api/v1/search", "search", true, true},
    {RouteId::similar, "GET", "/api/v1/models/{id}/similar", "similar", true, false},
    {RouteId::describe, "POST", "/api/v1/describe", "describe", true, true},
    {RouteId::mesh, "POST", "/api/v1/mesh", "mesh", true, true},
    {RouteId::list_models, "GET", "/api/v1/models", "list_models", false, false},
    {RouteId::labels, "GET", "/api/v1/labels", "labels", false, false},
    {RouteId::get_model, "GET", "/api/v1/models/{id}", "get_model", false, false},
    {RouteId::model_mesh, "GET", "/api/v1/models/{id}/mesh", "model_mesh", true, true},
    {RouteId::admin_ingest, "POST", "/api/v1/admin/models", "admin_ingest", true, true},
    {RouteId::admin_remove, "DELETE", "/api/v1/admin/models/{id}", "admin_remove", false, false},
    {RouteId::healthz, "GET", "/api/v1/healthz", "healthz", false, false},
    {RouteId::metrics, "GET", "/api/v1/metrics", "metrics", false, false},
}};

/// Segment-wise match; "{id}" takes any one non-empty segment. A trailing '/'
/// on the path is not accepted, so every resource has one spelling.
bool path_matches(std::string_view pattern, std::string_view path, std::optional<std::string>& id) {
  while (!pattern.empty() || !path.empty()) {
    if (pattern.empty() || path.empty() || pattern.front() != '/' || path.front() != '/') return false;
    pattern.remove_prefix(1);
    path.remove_prefix(1);
    auto pattern_end = pattern.find('/');
    auto path_end = path.find('/');
    std::string_view pattern_segment = pattern.substr(0, pattern_end);
    std::string_view path_segment = path.substr(0, path_end);
    if (path_segment.empty()) return false;
    if (pattern_segment == "{id}") {
      id = std::string(path_segment);
    } else if (pattern_segment != path_segment) {
      return false;
    }
    pattern = pattern_end == std::string_view::npos ? std::string_view{} : pattern.substr(pattern_end);
    path = path_end == std::string_view::npos ? std::string_view{} : path.substr(path_end);
  }
  return true;
}
}  // namespace

std::span<const Route> routes() noexcept { return route_table; }

std::string allowed_methods(std::string_view path) {
  std::string allowed;
  for (const auto& route : route_table) {
    std::optional<std::string> id;
    if (!path_matches(route.pattern, path, id)) continue;
    if (!allowed.empty()) allowed += ", ";
    allowed += route.method;
    if (route.method == "GET") allowed += ", HEAD";
  }
  return allowed;
}

Expected<RouteMatch> match_route(std::string_view method, std::string_view path) {
  bool path_known = false;
  // HEAD is GET without the body (RFC 9110 section 9.3.2): the server drops the body.
  const std::string_view wanted = method == "HEAD" ? std::string_view("GET") : method;
  for (const auto& route : route_table) {
    std::optional<std::string> id;
    if (!path_matches(route.pattern, path, id)) continue;
    path_known = true;
    if (route.method == wanted) return RouteMatch{&route, std::move(id)};
  }
  if (path_known) {
    return make_error(ErrorCode::method_not_allowed,
                      echoed(method) + " is not allowed here; allowed: " + allowed_methods(path));
  }
  return make_error(ErrorCode::not_found, "no such endpoint: " + echoed(path, 200));
}

}  // namespace topomatch::api
