// Request smuggling, over real sockets: each framing that a proxy in front
// and this server could read differently is sent on one connection with a
// second, "smuggled" request behind it. The server must answer 400, close the
// connection, and never answer (nor log) the smuggled request. Also: HEAD.
#include "serve_support.hpp"

#include <nlohmann/json.hpp>

using namespace topomatch;
using namespace topomatch::testing;
using json = nlohmann::json;

namespace {
/// A request that, when answered, shows in the log as "DELETE /api/v1/admin/models/77 ".
const std::string smuggled = "DELETE /api/v1/admin/models/77 HTTP/1.1\r\nHost: x\r\n\r\n";

std::string chunked(const std::string& body) {
  char size[32];
  std::snprintf(size, sizeof size, "%zx", body.size());
  return std::string(size) + "\r\n" + body + "\r\n0\r\n\r\n";
}

struct Attack {
  const char* name;
  std::string bytes;
};

std::vector<Attack> attacks() {
  const std::string post = "POST /api/v1/search HTTP/1.1\r\nHost: x\r\n";
  return {
      // Beast took gzip alone as "no body": the body became the next request.
      {"Transfer-Encoding: gzip", post + "Transfer-Encoding: gzip\r\n\r\n" + smuggled},
      {"Transfer-Encoding: identity with Content-Length",
       post + "Transfer-Encoding: identity\r\nContent-Length: 0\r\n\r\n" + smuggled},
      {"Content-Length then Transfer-Encoding: identity",
       post + "Content-Length: 0\r\nTransfer-Encoding: identity\r\n\r\n" + smuggled},
      {"Transfer-Encoding: gzip, chunked", post + "Transfer-Encoding: gzip, chunked\r\n\r\n" + chunked("x") + smuggled},
      {"Transfer-Encoding: chunked, identity", post + "Transfer-Encoding: chunked, identity\r\n\r\n" + smuggled},
      {"two Transfer-Encoding fields", post + "Transfer-Encoding: gzip\r\nTransfer-Encoding: chunked\r\n\r\n" +
                                           chunked("x") + smuggled},
      {"Transfer-Encoding: chunked with Content-Length",
       post + "Transfer-Encoding: chunked\r\nContent-Length: 5\r\n\r\n" + chunked("x") + smuggled},
      {"obs-fold in Transfer-Encoding", post + "Transfer-Encoding:\r\n chunked\r\n\r\n" + chunked("x") + smuggled},
      {"obs-fold in another header", post + "Content-Length: 0\r\nX-Note: a\r\n\tb\r\n\r\n" + smuggled},
      {"space before the colon", post + "Transfer-Encoding : chunked\r\n\r\n" + chunked("x") + smuggled},
      {"bare LF inside the head", post + "X-Note: a\nContent-Length: 0\r\n\r\n" + smuggled},
      {"Transfer-Encoding in HTTP/1.0",
       "POST /api/v1/search HTTP/1.0\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked("x") + smuggled},
      {"HTTP/1.1 without Host", "POST /api/v1/search HTTP/1.1\r\nContent-Length: 0\r\n\r\n" + smuggled},
      {"two Host headers", post + "Host: y\r\nContent-Length: 0\r\n\r\n" + smuggled},
      {"two Authorization headers",
       post + "Authorization: Bearer a\r\nAuthorization: Bearer b\r\nContent-Length: 0\r\n\r\n" + smuggled},
  };
}
}  // namespace

TEST_CASE("serve: framings a proxy could read differently are refused and the connection closed",
          "[server][serve][smuggling]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  const int port = server.port();
  for (const Attack& attack : attacks()) {
    INFO(attack.name);
    Connection c(port, std::chrono::seconds(10));
    REQUIRE(c.send_all(attack.bytes));
    auto reply = c.read_reply();
    CHECK(reply.status == 400);
    CHECK(reply.headers["connection"] == "close");
    const auto body = json::parse(reply.body, nullptr, false);
    REQUIRE_FALSE(body.is_discarded());
    CHECK(body["error"]["code"] == "bad_parameter");
    // Nothing more: the smuggled DELETE is never answered.
    CHECK(c.closed_by_peer());
  }
  // Sound framing on the same server still works, chunked included, and keeps the connection.
  {
    Connection c(port, std::chrono::seconds(30));
    REQUIRE(c.send_all("GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                       "POST /api/v1/describe HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n" +
                       chunked(generated_off(ShapeKind::torus, 0, 600))));
    CHECK(c.read_reply().status == 200);
    const auto described = c.read_reply();
    CHECK(described.status == 200);
  }
  CHECK(server.stop() == 0);
  const std::string log = server.log_text();
  CHECK(occurrences(log, "DELETE /api/v1/admin/models/77") == 0);
  CHECK(occurrences(log, "POST /api/v1/search 400 ") == attacks().size());
}

TEST_CASE("serve: a head of LF-only lines is refused at once, not at the read timeout", "[server][serve][smuggling]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  // Only the first line is sent: the refusal cannot wait for the head's end.
  Connection c(server.port(), std::chrono::seconds(5));
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(c.send_all("GET /api/v1/healthz HTTP/1.1\nHost: x\n"));
  const auto reply = c.read_reply();
  CHECK(reply.status == 400);
  CHECK(reply.body.find("LF without CR") != std::string::npos);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  CHECK(c.closed_by_peer());
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: a chunk-size or trailer line ending in a bare LF is refused at once", "[server][serve][smuggling]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  const std::string head = "POST /api/v1/describe HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
  // What a client that never sends a CR would send: Beast waits for one.
  for (const std::string& body : {std::string("3\nOF"), std::string("3\r\nOFF\r\n4\nOFF "),
                                  std::string("3\r\nOFF\r\n0\r\nX-T: 1\n")}) {
    INFO(body);
    Connection c(server.port(), std::chrono::seconds(5));
    const auto start = std::chrono::steady_clock::now();
    REQUIRE(c.send_all(head + body));
    const auto reply = c.read_reply();
    CHECK(reply.status == 400);
    CHECK(reply.body.find("LF without CR") != std::string::npos);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  }
  // Chunk data may hold any bytes, LF included, in every request of a
  // keep-alive connection.
  Connection ok(server.port(), std::chrono::seconds(10));
  for (int i = 0; i < 3; ++i) {
    INFO("request " << i);
    REQUIRE(ok.send_all(head + "5\r\na\nb\nc\r\n0\r\n\r\n"));
    const auto reply = ok.read_reply();
    CHECK(reply.status != 400);
    CHECK(reply.body.find("LF without CR") == std::string::npos);
  }
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: request bodies in flight are bounded by --max-body-memory, not by the connection count",
          "[server][serve][memory]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--max-body-memory", "1000000"});
  const auto head = [](std::size_t length) {
    return "POST /api/v1/search HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(length) + "\r\n\r\n";
  };
  // One client holds 700,000 bytes of the budget with an unfinished body.
  auto holder = std::make_unique<Connection>(server.port(), std::chrono::seconds(10));
  REQUIRE(holder->send_all(head(700'000) + std::string(1000, 'x')));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  {
    // A second body that would pass the budget is refused before it is read.
    Connection c(server.port(), std::chrono::seconds(5));
    REQUIRE(c.send_all(head(700'000)));
    const auto reply = c.read_reply();
    CHECK(reply.status == 503);
    CHECK(reply.headers.count("retry-after") == 1);
    CHECK(reply.body.find("--max-body-memory") != std::string::npos);
  }
  {
    // So is a chunked one, as soon as it grows past it.
    Connection c(server.port(), std::chrono::seconds(5));
    std::string chunked = "POST /api/v1/search HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
    for (int i = 0; i < 8; ++i) chunked += "10000\r\n" + std::string(0x10000, 'y') + "\r\n";
    c.send_all(chunked);  // the server may close before it has all of it
    const auto reply = c.read_reply();
    CHECK(reply.status == 503);
  }
  {
    // A small one still fits.
    Connection c(server.port(), std::chrono::seconds(10));
    REQUIRE(c.send_all(head(5) + "hello"));
    const auto reply = c.read_reply();
    CHECK(reply.status != 503);
  }
  // The holder gives up: its bytes are free again.
  holder.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Connection c(server.port(), std::chrono::seconds(10));
  REQUIRE(c.send_all(head(700'000) + std::string(700'000, 'z')));
  const auto reply = c.read_reply();
  CHECK(reply.status != 503);
  CHECK(reply.status == 415);  // read whole, and not a mesh
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: a path with a %-escape is refused, so a proxy rule on the raw prefix holds",
          "[server][serve][smuggling]") {
  TempDir dir;
  write_file(dir / "token", "secret-token-1234\n");
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--admin-token-file", (dir / "token").string()});
  for (const char* head : {"GET /api%2Fv1%2Fhealthz HTTP/1.1\r\nHost: x\r\n\r\n",
                           "DELETE /api/v1/admin%2Fmodels/1 HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer secret-token-1234\r\n\r\n",
                           "GET /api/v1/%6Dodels HTTP/1.1\r\nHost: x\r\n\r\n"}) {
    INFO(head);
    Connection c(server.port(), std::chrono::seconds(10));
    REQUIRE(c.send_all(head));
    const auto reply = c.read_reply();
    CHECK(reply.status == 400);
    const auto body = json::parse(reply.body, nullptr, false);
    REQUIRE_FALSE(body.is_discarded());
    CHECK(body["error"]["code"] == "bad_parameter");
    CHECK(body["error"]["message"].get<std::string>().find("%-escape") != std::string::npos);
  }
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: a chunk extension or trailer over the header limit is 431, not buffered", "[server][serve][smuggling]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  const std::string head = "POST /api/v1/describe HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
  // 200 KB of either: well over the 16 KiB header limit plus one read.
  std::string trailers;
  while (trailers.size() < 200 * 1024) trailers += "X-Filler: " + std::string(100, 'a') + "\r\n";
  const std::vector<std::pair<const char*, std::string>> floods = {
      {"trailer fields", head + "3\r\nabc\r\n0\r\n" + trailers + "\r\n"},
      {"a chunk extension", head + "3;x=" + std::string(200 * 1024, 'e') + "\r\nabc\r\n0\r\n\r\n"},
  };
  for (const auto& [name, bytes] : floods) {
    INFO(name);
    Connection c(server.port(), std::chrono::seconds(10));
    // The server may answer and close before all of it is sent.
    (void)c.send_all(bytes);
    const auto reply = c.read_reply();
    if (reply.status != 0) CHECK(reply.status == 431);
  }
  CHECK(server.stop() == 0);
  // Each was refused as too large, whatever the client managed to read.
  CHECK(occurrences(server.log_text(), "POST /api/v1/describe 431 ") == floods.size());
}

TEST_CASE("serve: an admin upload without the token is refused before its body is read or continued",
          "[server][serve][auth]") {
  TempDir dir;
  write_file(dir / "token", "secret-token-1234\n");
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--admin-token-file", (dir / "token").string()});
  const std::string post = "POST /api/v1/admin/models?name=x HTTP/1.1\r\nHost: x\r\n";
  for (const std::string& head : {post + "Content-Length: 50000000\r\n\r\n",
                                  post + "Content-Length: 5000\r\nExpect: 100-continue\r\n\r\n",
                                  post + "Transfer-Encoding: chunked\r\nAuthorization: Bearer wrong\r\n\r\n"}) {
    INFO(head);
    Connection c(server.port(), std::chrono::seconds(5));
    const auto start = std::chrono::steady_clock::now();
    REQUIRE(c.send_all(head));  // the head alone: no body follows
    const auto reply = c.read_reply();
    CHECK((reply.status == 401 || reply.status == 403));
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  }
  CHECK(server.stop() == 0);
  CHECK(occurrences(server.log_text(), "100 Continue") == 0);
}

TEST_CASE("serve: HEAD answers as GET without a body, and keep-alive framing holds", "[server][serve]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  Connection c(server.port());
  REQUIRE(c.send_all("HEAD /api/v1/healthz HTTP/1.1\r\nHost: x\r\n\r\nGET /api/v1/healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
  auto head = c.read_reply(true);
  CHECK(head.status == 200);
  CHECK(head.body.empty());
  const auto get = c.read_reply();
  REQUIRE(get.status == 200);
  // The HEAD answer announced the GET's length; the GET's bytes came next, not the HEAD's.
  CHECK(head.headers["content-length"] == std::to_string(get.body.size()));
  CHECK(json::parse(get.body)["status"] == "ok");
  Connection other(server.port());
  REQUIRE(other.send_all("HEAD /api/v1/search HTTP/1.1\r\nHost: x\r\n\r\nGET /api/v1/healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
  auto not_allowed = other.read_reply(true);
  CHECK(not_allowed.status == 405);
  CHECK(not_allowed.headers["allow"] == "POST");
  CHECK(other.read_reply().status == 200);
}
