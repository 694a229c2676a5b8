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

TEST_CASE("etag_matches: any listed tag, weak or strong, or a star", "[api][http_message]") {
  CHECK(etag_matches("\"abc\"", "\"abc\""));
  CHECK(etag_matches("W/\"abc\"", "\"abc\""));
  CHECK(etag_matches("\"x\", \"abc\"", "\"abc\""));
  CHECK(etag_matches(" \"x\" ,W/\"abc\" ", "\"abc\""));
  CHECK(etag_matches("*", "\"abc\""));
  CHECK_FALSE(etag_matches("\"abcd\"", "\"abc\""));
  CHECK_FALSE(etag_matches("abc", "\"abc\""));
  CHECK_FALSE(etag_matches("", "\"abc\""));
  CHECK_FALSE(etag_matches(",,", "\"abc\""));
}

TEST_CASE("accepts_gzip: gzip or star with a q above zero", "[api][http_message]") {
  CHECK(accepts_gzip("gzip"));
  CHECK(accepts_gzip("gzip, deflate, br, zstd"));
  CHECK(accepts_gzip("br;q=1.0, GZIP;q=0.5"));
  CHECK(accepts_gzip("*"));
  CHECK(accepts_gzip("gzip;q=0.001"));
  CHECK_FALSE(accepts_gzip("gzip;q=0"));
  CHECK_FALSE(accepts_gzip("gzip;q=0.000"));
  CHECK_FALSE(accepts_gzip("deflate, br"));
  CHECK_FALSE(accepts_gzip("identity"));
  CHECK_FALSE(accepts_gzip("xgzip"));
  CHECK_FALSE(accepts_gzip(""));
}

TEST_CASE("valid_utf8 takes well-formed UTF-8 only", "[api][http_message]") {
  using topomatch::api::valid_utf8;
  CHECK(valid_utf8(""));
  CHECK(valid_utf8("plain ascii"));
  CHECK(valid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x88"));  // e-acute, euro, a cat
  CHECK_FALSE(valid_utf8("\xff"));
  CHECK_FALSE(valid_utf8("caf\xc3"));              // cut in the middle of a sequence
  CHECK_FALSE(valid_utf8("\xc0\xaf"));             // overlong '/'
  CHECK_FALSE(valid_utf8("\xed\xa0\x80"));         // a surrogate
  CHECK_FALSE(valid_utf8("\xf4\x90\x80\x80"));     // past U+10FFFF
  CHECK_FALSE(valid_utf8("a\x80z"));               // a lone continuation byte
}
