#include "topomatch/api/http_error.hpp"

#include <catch2/catch.hpp>

using namespace topomatch;
using namespace topomatch::api;

TEST_CASE("http_status follows the table of docs/api.md", "[api][http_error]") {
  CHECK(http_status(ErrorCode::unknown_format) == 415);
  CHECK(http_status(ErrorCode::parse_error) == 422);
  CHECK(http_status(ErrorCode::mesh_too_large) == 413);
  CHECK(http_status(ErrorCode::body_too_large) == 413);
  CHECK(http_status(ErrorCode::headers_too_large) == 431);
  CHECK(http_status(ErrorCode::bad_parameter) == 400);
  CHECK(http_status(ErrorCode::unauthorized) == 401);
  CHECK(http_status(ErrorCode::forbidden) == 403);
  CHECK(http_status(ErrorCode::not_found) == 404);
  CHECK(http_status(ErrorCode::method_not_allowed) == 405);
  CHECK(http_status(ErrorCode::timeout) == 408);
  CHECK(http_status(ErrorCode::busy) == 503);
  CHECK(http_status(ErrorCode::database_error) == 500);
}

TEST_CASE("error_response has the JSON body and the headers its status needs", "[api][http_error]") {
  auto busy = error_response(Error{ErrorCode::busy, "full"});
  CHECK(busy.status == 503);
  CHECK(busy.header("retry-after") == std::to_string(busy_retry_after_seconds));
  auto body = nlohmann::json::parse(busy.body);
  CHECK(body["error"]["code"] == "busy");
  CHECK(body["error"]["message"] == "full");

  auto unauthorized = error_response(Error{ErrorCode::unauthorized, "no token"});
  CHECK(unauthorized.status == 401);
  CHECK(unauthorized.header("WWW-Authenticate") == "Bearer");

  // A message quoting invalid UTF-8 from a client must still give valid JSON.
  auto bad = error_response(Error{ErrorCode::bad_parameter, "name '\xff\xfe'"});
  CHECK(bad.status == 400);
  CHECK_NOTHROW(nlohmann::json::parse(bad.body));
}
