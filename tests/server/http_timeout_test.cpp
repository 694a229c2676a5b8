// Slow and stalled clients must not hold a connection: the read timeout cuts a
// client that trickles its headers (with 408), the idle timeout closes a
// keep-alive connection that sends nothing.
#include "serve_support.hpp"

using namespace topomatch;
using namespace topomatch::testing;

TEST_CASE("http: a client sending headers one byte a second is cut off with 408", "[server][http_timeout]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--read-timeout-ms", "1500"});
  Connection c(server.port());
  const std::string request = "GET /api/v1/healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nUser-Agent: slow\r\n\r\n";
  // One byte, then up to a second waiting for the server to answer or close.
  // Without the read timeout the whole request (~70 s) would go through and
  // the answer would be a 200; the generous bound only keeps a broken server
  // from stalling the suite and is no speed test.
  constexpr std::size_t bytes_within_timeout_plus_slack = 1 + 1 + 10;
  std::size_t sent = 0;
  bool cut_off = false;
  while (sent < request.size() && sent < bytes_within_timeout_plus_slack) {
    if (!c.send_all(request.substr(sent, 1))) {
      cut_off = true;
      break;
    }
    ++sent;
    if (c.readable_within(std::chrono::seconds(1))) {
      cut_off = true;
      break;
    }
  }
  INFO("bytes sent before the server reacted: " << sent);
  REQUIRE(cut_off);
  CHECK(sent < request.size());
  auto reply = c.read_reply();
  CHECK(reply.status == 408);
  CHECK(reply.body.find("\"timeout\"") != std::string::npos);
  CHECK(c.closed_by_peer());
  CHECK(server.log_text().find(" 408 ") != std::string::npos);
}

TEST_CASE("http: an idle keep-alive connection is closed, an active one is kept", "[server][http_timeout]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--idle-timeout-ms", "500"});
  Connection c(server.port());
  // Two requests on one connection: keep-alive works.
  REQUIRE(c.send_all(http_request_bytes("GET", "/api/v1/healthz", "", {}, true)));
  CHECK(c.read_reply().status == 200);
  REQUIRE(c.send_all(http_request_bytes("GET", "/api/v1/healthz", "", {}, true)));
  CHECK(c.read_reply().status == 200);
  // Then silence: the server closes without answering anything.
  CHECK(c.closed_by_peer());

  Connection silent(server.port());
  CHECK(silent.closed_by_peer());
  CHECK(http_call(server.port(), "GET", "/api/v1/healthz").status == 200);
}
