#include "topomatch/api/http_message.hpp"

#include <catch2/catch.hpp>

using namespace topomatch::api;

TEST_CASE("header lookup is ASCII case-insensitive and returns the first match", "[api][http_message]") {
  Request request;
  request.headers = {{"Content-Type", "model/stl"}, {"X-Dup", "first"}, {"x-dup", "second"}};
  CHECK(request.header("content-type") == "model/stl");
  CHECK(request.header("CONTENT-TYPE") == "model/stl");
  CHECK(request.header("X-DUP") == "first");
  CHECK_FALSE(request.header("Content-Typ"));
  Response response;
  response.headers = {{"Retry-After", "1"}};
  CHECK(response.header("retry-after") == "1");
  CHECK_FALSE(response.header("Allow"));
}

TEST_CASE("iequals compares lengths and ASCII letters only", "[api][http_message]") {
  CHECK(iequals("Bearer", "bEARER"));
  CHECK_FALSE(iequals("Bearer", "Bearer "));
  CHECK_FALSE(iequals("a", "b"));
  CHECK(iequals("", ""));
  CHECK_FALSE(iequals("\xc3\xa9", "\xc3\x89"));  // no Unicode folding
}
