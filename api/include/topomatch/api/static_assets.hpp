// The files of the web page (web/), which the server answers at "/" and
// below next to the JSON API. The bytes are the caller's (the server embeds
// them at build time); api only knows how to answer a request for one.
#pragma once

#include "topomatch/api/http_message.hpp"

#include <span>
#include <string_view>

namespace topomatch::api {

struct StaticAsset {
  std::string_view path;          ///< the request path it answers ("/" for the page itself)
  std::string_view content_type;  ///< with a charset for text
  std::string_view body;
  std::string_view gzip_body;     ///< body gzip-compressed; empty when compressing does not pay
  std::string_view etag;          ///< strong ETag, quoted: a hash of body
};

/// What the page may load and from where: its own scripts, styles, images
/// and API only; no inline script or style, no other origin, no framing.
inline constexpr std::string_view page_content_security_policy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// The asset at `path`, or nullptr.
const StaticAsset* find_asset(std::span<const StaticAsset> assets, std::string_view path) noexcept;

/// The answer to a GET of `asset`: 304 (no body, no Content-Type) when the
/// request's If-None-Match names its ETag, else 200 with the body, gzipped
/// (Content-Encoding: gzip) when the request accepts gzip and there is a
/// gzip body. Always: ETag, Cache-Control: no-cache (revalidate, then use
/// the copy), Vary: Accept-Encoding, the Content-Security-Policy above,
/// X-Content-Type-Options: nosniff and Referrer-Policy: no-referrer.
Response static_asset_response(const StaticAsset& asset, const Request& request);

}  // namespace topomatch::api
