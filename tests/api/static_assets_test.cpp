#include "topomatch/api/static_assets.hpp"

#include <catch2/catch.hpp>

#include <array>

using namespace topomatch::api;

namespace {
const std::array<StaticAsset, 2> test_assets{{
    {"/", "text/html; charset=utf-8", "<!doctype html>", "", "\"page-1\""},
    {"/js/app.js", "text/javascript; charset=utf-8", "export {};", "GZ", "\"app-1\""},
}};
}  // namespace

TEST_CASE("find_asset looks paths up exactly", "[api][static_assets]") {
  CHECK(find_asset(test_assets, "/") == &test_assets[0]);
  CHECK(find_asset(test_assets, "/js/app.js") == &test_assets[1]);
  CHECK(find_asset(test_assets, "/js/app.js/") == nullptr);
  CHECK(find_asset(test_assets, "/JS/app.js") == nullptr);
  CHECK(find_asset(test_assets, "/index.html") == nullptr);
  CHECK(find_asset({}, "/") == nullptr);
}

TEST_CASE("static_asset_response: body, type, caching and security headers", "[api][static_assets]") {
  Request plain{"GET", "/", {}, ""};
  Response page = static_asset_response(test_assets[0], plain);
  CHECK(page.status == 200);
  CHECK(page.content_type == "text/html; charset=utf-8");
  CHECK(page.body == "<!doctype html>");
  CHECK(page.header("ETag") == "\"page-1\"");
  CHECK(page.header("Cache-Control") == "no-cache");
  CHECK(page.header("X-Content-Type-Options") == "nosniff");
  const auto csp = std::string(page.header("Content-Security-Policy").value_or(""));
  CHECK(csp.find("default-src 'none'") != std::string::npos);
  CHECK(csp.find("script-src 'self'") != std::string::npos);
  CHECK(csp.find("unsafe-inline") == std::string::npos);
  CHECK(csp.find("unsafe-eval") == std::string::npos);
  CHECK(csp.find("http") == std::string::npos);  // no other origin named
  CHECK_FALSE(page.header("Content-Encoding"));
}

TEST_CASE("static_asset_response gzips only for clients that accept it", "[api][static_assets]") {
  Request gzip{"GET", "/js/app.js", {{"Accept-Encoding", "gzip, br"}}, ""};
  Response zipped = static_asset_response(test_assets[1], gzip);
  CHECK(zipped.body == "GZ");
  CHECK(zipped.header("Content-Encoding") == "gzip");
  CHECK(zipped.header("Vary") == "Accept-Encoding");
  Request identity{"GET", "/js/app.js", {{"Accept-Encoding", "br"}}, ""};
  CHECK(static_asset_response(test_assets[1], identity).body == "export {};");
  // No gzip copy: the body as it is, whatever the client accepts.
  Response page = static_asset_response(test_assets[0], gzip);
  CHECK(page.body == "<!doctype html>");
  CHECK_FALSE(page.header("Content-Encoding"));
}

TEST_CASE("static_asset_response answers 304 to a matching If-None-Match", "[api][static_assets]") {
  Request again{"GET", "/js/app.js", {{"If-None-Match", "\"old\", \"app-1\""}, {"Accept-Encoding", "gzip"}}, ""};
  Response not_modified = static_asset_response(test_assets[1], again);
  CHECK(not_modified.status == 304);
  CHECK(not_modified.body.empty());
  CHECK(not_modified.content_type.empty());
  CHECK(not_modified.header("ETag") == "\"app-1\"");
  Request changed{"GET", "/js/app.js", {{"If-None-Match", "\"app-0\""}}, ""};
  CHECK(static_asset_response(test_assets[1], changed).status == 200);
}
