#include "topomatch/api/static_assets.hpp"

#include <string>

namespace topomatch::api {

const StaticAsset* find_asset(std::span<const StaticAsset> assets, std::string_view path) noexcept {
  for (const auto& asset : assets) {
    if (asset.path == path) return &asset;
  }
  return nullptr;
}

Response static_asset_response(const StaticAsset& asset, const Request& request) {
  Response response;
  response.headers = {{"ETag", std::string(asset.etag)},
                      {"Cache-Control", "no-cache"},
                      {"Vary", "Accept-Encoding"},
                      {"Content-Security-Policy", std::string(page_content_security_policy)},
                      {"X-Content-Type-Options", "nosniff"},
                      {"Referrer-Policy", "no-referrer"}};
  if (auto tags = request.header("If-None-Match"); tags && etag_matches(*tags, asset.etag)) {
    response.status = 304;
    response.content_type.clear();
    return response;
  }
  response.content_type = std::string(asset.content_type);
  if (!asset.gzip_body.empty() && accepts_gzip(request.header("Accept-Encoding").value_or(""))) {
    response.headers.push_back({"Content-Encoding", "gzip"});
    response.body = std::string(asset.gzip_body);
  } else {
    response.body = std::string(asset.body);
  }
  return response;
}

}  // namespace topomatch::api
