#include "topomatch/api/request_head.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace topomatch;
using namespace topomatch::api;

namespace {
std::string head(const std::string& fields, const std::string& version = "HTTP/1.1") {
  return "POST /api/v1/search " + version + "\r\nHost: x\r\n" + fields;
}
}  // namespace

TEST_CASE("framing_error accepts sound framing", "[api][request_head]") {
  for (const std::string& fields : {std::string(""), std::string("Content-Length: 12\r\n"),
                                    std::string("Transfer-Encoding: chunked\r\n"),
                                    std::string("transfer-encoding:   CHUNKED  \r\nX-Note: a, b\r\n"),
                                    std::string("X-Empty:\r\nContent-Type: model/off\r\n")}) {
    INFO(fields);
    CHECK_FALSE(framing_error(head(fields)));
  }
  CHECK_FALSE(framing_error("GET /api/v1/healthz HTTP/1.0\r\nContent-Length: 0\r\n"));
}

TEST_CASE("framing_error: one Host in HTTP/1.1, at most one Host and one Authorization", "[api][request_head]") {
  CHECK(framing_error("GET /api/v1/healthz HTTP/1.1\r\nAccept: */*\r\n")->message.find("without Host") !=
        std::string::npos);
  CHECK(framing_error(head("Host: y\r\n"))->message.find("two Host") != std::string::npos);
  CHECK(framing_error(head("Authorization: Bearer a\r\nauthorization: Bearer b\r\n"))->message.find("two Authorization") !=
        std::string::npos);
  CHECK_FALSE(framing_error(head("Authorization: Bearer a\r\n")));
  CHECK_FALSE(framing_error("GET /api/v1/healthz HTTP/1.0\r\n"));  // 1.0 needs no Host
}

TEST_CASE("framing_error refuses what two parsers could frame differently", "[api][request_head]") {
  struct Case {
    std::string fields;
    std::string why;  // a word the message must hold
  };
  for (const Case& c : std::vector<Case>{
           {"Transfer-Encoding: gzip\r\n", "not chunked"},
           {"Transfer-Encoding: identity\r\nContent-Length: 5\r\n", "Content-Length"},
           {"Content-Length: 5\r\nTransfer-Encoding: identity\r\n", "Content-Length"},
           {"Transfer-Encoding: identity\r\n", "not chunked"},
           {"Transfer-Encoding: gzip, chunked\r\n", "more than chunked"},
           {"Transfer-Encoding: gzip\r\nTransfer-Encoding: chunked\r\n", "more than chunked"},
           {"Transfer-Encoding: chunked, chunked\r\n", "more than chunked"},
           {"Transfer-Encoding: chunked, identity\r\n", "not chunked"},
           {"Transfer-Encoding: chunked;ext=1\r\n", "not chunked"},
           {"Transfer-Encoding: chunked\r\nContent-Length: 3\r\n", "Content-Length"},
           {"Transfer-Encoding:\r\n", "empty"},
           {"Transfer-Encoding:\r\n chunked\r\n", "folding"},
           {"X-Note: a\r\n\tb\r\n", "folding"},
           {"Transfer-Encoding : chunked\r\n", "colon"},
           {"X-Note: a\nTransfer-Encoding: chunked\r\n", "LF"},
           {"X-Note: a\rTransfer-Encoding: chunked\r\n", "CR"},
       }) {
    INFO(c.fields);
    const auto error = framing_error(head(c.fields));
    REQUIRE(error);
    CHECK(error->code == ErrorCode::bad_parameter);
    CHECK(error->message.find(c.why) != std::string::npos);
  }
  const auto old = framing_error(head("Transfer-Encoding: chunked\r\n", "HTTP/1.0"));
  REQUIRE(old);
  CHECK(old->message.find("HTTP/1.0") != std::string::npos);
}

TEST_CASE("framing_error quotes header values cut short and printable", "[api][request_head]") {
  const auto error = framing_error(head("Transfer-Encoding: " + std::string(200, 'z') + "\x01\r\n"));
  REQUIRE(error);
  CHECK(error->message.size() < 200);
  CHECK(error->message.find('\x01') == std::string::npos);
}
