// Plain request and response values of the HTTP API: what server/ hands to
// handle_request and what it writes back. No Beast here, so api/ is testable
// without sockets.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch::api {

struct Header {
  std::string name;   ///< as sent; looked up case-insensitively
  std::string value;
};

struct Request {
  std::string method;            ///< "GET", "POST", ... (upper case, as on the wire)
  std::string target;            ///< path plus optional "?query", still percent-encoded
  std::vector<Header> headers;
  std::string body;              ///< whole body; the server has already applied its size limit
  /// Set by the server once the client has gone: a query's extraction stops
  /// at its next budget check (CpuBudget::cancel_on). Null: never.
  std::shared_ptr<const std::atomic<bool>> cancelled{};

  /// The first header named `name` (ASCII case-insensitive), or nullopt.
  std::optional<std::string_view> header(std::string_view name) const noexcept;
};

struct Response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::vector<Header> headers;   ///< extra headers (Allow, Retry-After, WWW-Authenticate)
  std::string body;

  /// The first extra header named `name` (ASCII case-insensitive), or nullopt.
  std::optional<std::string_view> header(std::string_view name) const noexcept;
};

/// ASCII case-insensitive equality, for header names and tokens.
bool iequals(std::string_view a, std::string_view b) noexcept;

/// A client's text as an error message may echo it: at most `max` bytes,
/// with "..." and the full length when cut (a 10 KB method name is not
/// sent back whole).
std::string echoed(std::string_view text, std::size_t max = 40);

/// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or
/// code points past U+10FFFF): what a stored name or label must be, so that
/// what the page shows is what a filter finds.
bool valid_utf8(std::string_view text) noexcept;

/// Whether an If-None-Match header value (a comma-separated list of entity
/// tags, weak or strong, or "*") names `etag` (quoted, as sent in ETag), by
/// the weak comparison RFC 9110 asks for: the answer is then 304.
bool etag_matches(std::string_view if_none_match, std::string_view etag) noexcept;

/// Whether an Accept-Encoding header value accepts gzip (listed, or "*",
/// with a q above 0).
bool accepts_gzip(std::string_view accept_encoding) noexcept;

}  // namespace topomatch::api
