// `topomatch serve` over real loopback sockets: uploads (raw and multipart),
// auth, limits, malformed HTTP, busy answers, shutdown and restart.
#include "serve_support.hpp"

#include <nlohmann/json.hpp>

#include <atomic>

using namespace topomatch;
using namespace topomatch::testing;
using json = nlohmann::json;

namespace {
const std::string& small_creature() {
  static const std::string bytes = generated_off(ShapeKind::creature, 0, 700);
  return bytes;
}
const std::string& small_torus() {
  static const std::string bytes = generated_off(ShapeKind::torus, 0, 700);
  return bytes;
}
const std::string& big_creature() {
  static const std::string bytes = generated_off(ShapeKind::creature, 2, 5000);
  return bytes;
}
std::string multipart_body(const std::string& bytes) {
  return "--XB\r\nContent-Disposition: form-data; name=\"mesh\"; filename=\"cat.off\"\r\n"
         "Content-Type: application/octet-stream\r\n\r\n" +
         bytes + "\r\n--XB--\r\n";
}
const std::pair<std::string, std::string> multipart_type{"Content-Type", "multipart/form-data; boundary=XB"};
const std::pair<std::string, std::string> bearer{"Authorization", "Bearer let-me-in"};

/// Heavy requests queued or running, from the `topomatch_worker_queue_depth` gauge; -1 when absent.
int queue_depth(int port) {
  const std::string text = http_call(port, "GET", "/api/v1/metrics").body;
  const std::string series = "\ntopomatch_worker_queue_depth ";
  const auto at = text.find(series);
  return at == std::string::npos ? -1 : std::stoi(text.substr(at + series.size()));
}

std::string error_code(const HttpReply& reply) {
  auto body = json::parse(reply.body, nullptr, false);
  return body.is_discarded() ? "(not json)" : body["error"]["code"].get<std::string>();
}
}  // namespace

TEST_CASE("serve: raw and multipart uploads, admin auth, listing and logs", "[server][serve]") {
  TempDir dir;
  write_file(dir / "token", "let-me-in\n");
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--admin-token-file", (dir / "token").string()});
  const int port = server.port();

  auto no_token = http_call(port, "POST", "/api/v1/admin/models", small_torus());
  CHECK(no_token.status == 401);
  CHECK(error_code(no_token) == "unauthorized");
  auto wrong = http_call(port, "POST", "/api/v1/admin/models", small_torus(), {{"Authorization", "Bearer nope"}});
  CHECK(wrong.status == 403);

  auto raw = http_call(port, "POST", "/api/v1/admin/models?name=torus&label=ring", small_torus(), {bearer});
  REQUIRE(raw.status == 201);
  auto torus_id = json::parse(raw.body)["id"].get<int>();
  auto multi = http_call(port, "POST", "/api/v1/admin/models?label=animal", multipart_body(small_creature()),
                         {bearer, multipart_type});
  REQUIRE(multi.status == 201);
  CHECK(json::parse(multi.body)["name"] == "cat.off");
  auto again = http_call(port, "POST", "/api/v1/admin/models", small_torus(), {bearer});
  CHECK(again.status == 200);
  CHECK(json::parse(again.body)["id"] == torus_id);

  auto by_raw = http_call(port, "POST", "/api/v1/search?k=5", small_torus(), {{"Content-Type", "model/x-off"}});
  REQUIRE(by_raw.status == 200);
  auto results = json::parse(by_raw.body)["results"];
  REQUIRE(results.size() == 2);
  CHECK(results[0]["id"] == torus_id);
  auto by_form = http_call(port, "POST", "/api/v1/search?k=1&explain=1", multipart_body(small_creature()), {multipart_type});
  REQUIRE(by_form.status == 200);
  CHECK(json::parse(by_form.body)["results"][0]["name"] == "cat.off");
  CHECK(json::parse(by_form.body)["results"][0]["pairs"].size() > 0);

  auto similar = http_call(port, "GET", "/api/v1/models/" + std::to_string(torus_id) + "/similar?k=3");
  REQUIRE(similar.status == 200);
  CHECK(json::parse(similar.body)["results"].size() == 1);
  auto described = http_call(port, "POST", "/api/v1/describe?format=off", small_torus());
  REQUIRE(described.status == 200);
  CHECK(json::parse(described.body)["mesh"]["genus"] == 1);
  auto listed = json::parse(http_call(port, "GET", "/api/v1/models?label=ring").body);
  CHECK(listed["total"] == 1);
  CHECK(json::parse(http_call(port, "GET", "/api/v1/healthz").body)["models"] == 2);
  auto metrics = http_call(port, "GET", "/api/v1/metrics");
  REQUIRE(metrics.status == 200);
  CHECK(metrics.body.find("topomatch_http_requests_total{endpoint=\"search\",status=\"200\"} 2") != std::string::npos);
  CHECK(metrics.body.find("topomatch_models_stored 2") != std::string::npos);

  auto removed = http_call(port, "DELETE", "/api/v1/admin/models/" + std::to_string(torus_id), "", {bearer});
  CHECK(removed.status == 200);
  CHECK(http_call(port, "GET", "/api/v1/models/" + std::to_string(torus_id)).status == 404);

  CHECK(server.stop() == 0);
  // One log line per request: method, path, status, bytes, milliseconds.
  std::string log = server.log_text();
  CHECK(occurrences(log, "POST /api/v1/search 200 ") == 2);
  CHECK(occurrences(log, "POST /api/v1/admin/models 401 ") == 1);
  CHECK(occurrences(log, "GET /api/v1/healthz 200 ") == 1);
  CHECK(log.find("ms\n") != std::string::npos);
}

TEST_CASE("serve: the web page and its files, with their types, caching and policy", "[server][serve]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  const int port = server.port();
  Connection connection(port);
  auto get = [&](const std::string& target, std::vector<std::pair<std::string, std::string>> headers = {}) {
    REQUIRE(connection.send_all(http_request_bytes("GET", target, "", headers, true)));
    return connection.read_reply();
  };
  auto page = get("/");
  REQUIRE(page.status == 200);
  CHECK(page.headers["content-type"] == "text/html; charset=utf-8");
  if (page.body.find("built without its web page") != std::string::npos) {
    CHECK(get("/vendor/three.core.js").status == 404);
    WARN("SKIPPED: this build has no web page (web/node_modules missing: make setup runs npm ci)");
    return;
  }
  CHECK(page.body.find("<script type=\"module\" src=\"/js/app.js\"></script>") != std::string::npos);
  const std::string csp = page.headers["content-security-policy"];
  CHECK(csp.find("script-src 'self'") != std::string::npos);
  CHECK(csp.find("unsafe-inline") == std::string::npos);
  CHECK(page.headers["x-content-type-options"] == "nosniff");
  CHECK(page.headers["cache-control"] == "no-cache");

  auto three = get("/vendor/three.core.js", {{"Accept-Encoding", "gzip"}});
  REQUIRE(three.status == 200);
  CHECK(three.headers["content-type"] == "text/javascript; charset=utf-8");
  CHECK(three.headers["content-encoding"] == "gzip");
  CHECK(three.body.substr(0, 2) == "\x1f\x8b");
  const std::string etag = three.headers["etag"];
  REQUIRE(!etag.empty());
  // A 304 carries no body and says none: the next answer on the connection still parses.
  auto unchanged = get("/vendor/three.core.js", {{"If-None-Match", etag}});
  CHECK(unchanged.status == 304);
  CHECK(unchanged.body.empty());
  CHECK(get("/style.css").headers["content-type"] == "text/css; charset=utf-8");
  auto missing = get("/nothing-here.js");
  CHECK(missing.status == 404);
  CHECK(error_code(missing) == "not_found");
  // HEAD: the GET's headers and length, no body, and the connection still in step.
  REQUIRE(connection.send_all(http_request_bytes("HEAD", "/style.css", "", {}, true) +
                              http_request_bytes("GET", "/style.css", "", {}, true)));
  auto head = connection.read_reply(true);
  CHECK(head.status == 200);
  CHECK(head.body.empty());
  auto style = connection.read_reply();
  REQUIRE(style.status == 200);
  CHECK(head.headers["content-length"] == std::to_string(style.body.size()));
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: admin disabled without a token file, and says so at start", "[server][serve]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log");
  auto reply = http_call(server.port(), "POST", "/api/v1/admin/models", small_torus(), {bearer});
  CHECK(reply.status == 403);
  CHECK(error_code(reply) == "forbidden");
  CHECK(server.log_text().find("admin endpoints are disabled") != std::string::npos);
}

namespace {

/// GLIBC_TUNABLES as the running process `pid` has it ("" when unset).
std::string tunables_of(pid_t pid) {
  const std::string env = read_file("/proc/" + std::to_string(pid) + "/environ");
  const std::string key = "GLIBC_TUNABLES=";
  for (std::size_t at = 0; at < env.size();) {
    const std::size_t end = std::min(env.find('\0', at), env.size());
    if (env.compare(at, key.size(), key) == 0) return env.substr(at + key.size(), end - at - key.size());
    at = end + 1;
  }
  return {};
}

}  // namespace

TEST_CASE("serve: runs with glibc's heaps on huge pages unless told otherwise", "[server][serve]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("a sanitizer build does not re-execute (server/src/app/allocator.cpp)");
  return;
#endif
  // The re-exec keeps the pid: the process the test started serves, with the
  // allocator settings in its environment.
  TempDir dir;
  {
    ServerProcess server(dir / "models.db", dir / "serve.log");
    const std::string t = tunables_of(server.pid());
    // (glibc rewrites the variable as it parses it: top_pad, which it
    // applies, is not always left in the visible copy.)
    CHECK(t.find("glibc.malloc.hugetlb=1") != std::string::npos);
    CHECK(http_call(server.port(), "GET", "/api/v1/healthz").status == 200);
  }
  // A setting of the user's own is kept as it is.
  REQUIRE(::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0", 1) == 0);
  ServerProcess server(dir / "models.db", dir / "serve2.log");
  ::unsetenv("GLIBC_TUNABLES");
  CHECK(tunables_of(server.pid()) == "glibc.malloc.hugetlb=0");
  CHECK(http_call(server.port(), "GET", "/api/v1/healthz").status == 200);
}

TEST_CASE("serve: limits on bodies, meshes and headers, malformed HTTP", "[server][serve]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log",
                       {"--max-body-bytes", "1000000", "--max-vertices", "2000", "--max-header-count", "20"});
  const int port = server.port();

  auto big_body = http_call(port, "POST", "/api/v1/search", std::string(1100000, 'x'));
  CHECK(big_body.status == 413);
  CHECK(error_code(big_body) == "body_too_large");

  // With Expect: 100-continue the refusal comes before any body byte is sent.
  {
    Connection c(port);
    REQUIRE(c.send_all("POST /api/v1/search HTTP/1.1\r\nHost: x\r\nContent-Length: 1100000\r\nExpect: 100-continue\r\n\r\n"));
    auto reply = c.read_reply();
    CHECK(reply.status == 413);
  }
  {
    Connection c(port);
    std::string mesh = small_torus();
    REQUIRE(c.send_all("POST /api/v1/describe HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Length: " +
                       std::to_string(mesh.size()) + "\r\nExpect: 100-continue\r\n\r\n"));
    auto interim = c.read_reply();
    CHECK(interim.status == 100);
    REQUIRE(c.send_all(mesh));
    CHECK(c.read_reply().status == 200);
  }

  auto big_mesh = http_call(port, "POST", "/api/v1/search", generated_off(ShapeKind::sphere, 0, 2600));
  CHECK(big_mesh.status == 413);
  CHECK(error_code(big_mesh) == "mesh_too_large");
  auto unknown = http_call(port, "POST", "/api/v1/search", "this is no mesh\n");
  CHECK(unknown.status == 415);
  auto unreadable = http_call(port, "POST", "/api/v1/search", "OFF\n4 4 0\n0 0 0\n1 0 0\n", {{"Content-Type", "model/x-off"}});
  CHECK(unreadable.status == 422);
  CHECK(json::parse(unreadable.body)["error"]["message"].get<std::string>().size() > 0);
  CHECK(http_call(port, "GET", "/api/v1/search").status == 405);
  CHECK(http_call(port, "GET", "/api/v1/nothing").status == 404);
  CHECK(http_call(port, "POST", "/api/v1/search?k=zero", small_torus()).status == 400);

  std::vector<std::pair<std::string, std::string>> many;
  for (int i = 0; i < 30; ++i) many.emplace_back("X-Filler-" + std::to_string(i), "1");
  // Header overflows are 431 (RFC 6585) with the JSON error body, not a generic 400.
  auto too_many = http_call(port, "GET", "/api/v1/healthz", "", many);
  CHECK(too_many.status == 431);
  CHECK(error_code(too_many) == "headers_too_large");
  CHECK(too_many.headers["content-type"] == "application/json");
  CHECK(json::parse(too_many.body)["error"]["message"].get<std::string>().find("20") != std::string::npos);
  auto too_long = http_call(port, "GET", "/api/v1/healthz", "", {{"X-Big", std::string(20000, 'a')}});
  CHECK(too_long.status == 431);
  CHECK(error_code(too_long) == "headers_too_large");
  CHECK(json::parse(too_long.body)["error"]["message"].get<std::string>().find("16384") != std::string::npos);

  for (const std::string& garbage : std::vector<std::string>{"GARBAGE\r\n\r\n", "GET / HTTP/9.9\r\n\r\n", "GET /api/v1/healthz HTTP/1.1\r\nBad Header\r\n\r\n",
                              "POST /api/v1/search HTTP/1.1\r\nContent-Length: -5\r\n\r\n",
                              std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11) + "\r\n\r\n"}) {
    Connection c(port);
    REQUIRE(c.send_all(garbage));
    auto reply = c.read_reply();
    INFO(garbage);
    CHECK(reply.status == 400);
    CHECK(c.closed_by_peer());
  }
  // Still serving after all of that.
  CHECK(http_call(port, "GET", "/api/v1/healthz").status == 200);
  CHECK(server.stop() == 0);
}

TEST_CASE("serve: a full worker queue answers 503 with Retry-After at once", "[server][serve]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--threads", "1", "--queue", "1"});
  const int port = server.port();
  const std::string& mesh = big_creature();
  std::vector<HttpReply> replies(6);
  std::vector<std::thread> clients;
  for (auto& reply : replies) {
    clients.emplace_back([&, port] { reply = http_call(port, "POST", "/api/v1/search", mesh); });
  }
  for (auto& c : clients) c.join();
  int ok = 0, busy = 0;
  for (const auto& reply : replies) {
    if (reply.status == 200) ++ok;
    if (reply.status == 503) {
      ++busy;
      CHECK(reply.headers.count("retry-after") == 1);
      CHECK(error_code(reply) == "busy");
    }
  }
  CHECK(ok + busy == 6);
  CHECK(ok >= 1);
  CHECK(busy >= 1);
  CHECK(http_call(port, "GET", "/api/v1/metrics").body.find("topomatch_busy_rejections_total " + std::to_string(busy)) !=
        std::string::npos);
}

TEST_CASE("serve: SIGTERM finishes the request in flight, a restart keeps every model", "[server][serve]") {
  TempDir dir;
  write_file(dir / "token", "let-me-in");
  std::vector<std::string> args = {"--admin-token-file", (dir / "token").string()};
  std::vector<std::string> names;
  {
    ServerProcess server(dir / "models.db", dir / "serve.log", args);
    for (int pose = 0; pose < 3; ++pose) {
      auto reply = http_call(server.port(), "POST", "/api/v1/admin/models?name=pose" + std::to_string(pose),
                             generated_off(ShapeKind::creature, pose + 10, 600), {bearer});
      REQUIRE(reply.status == 201);
      names.push_back("pose" + std::to_string(pose));
    }
    // Signal while the search is on the worker pool (the gauge counts it from
    // the moment its body has been read; a 5k-vertex extraction takes a few
    // hundred ms). A fixed 100 ms sleep could signal a loaded machine's server
    // before it had read the request, and closing a connection whose request
    // it has not begun to read is its right. Should the answer come before
    // the poll sees the job, the signal comes after it, and this run checks
    // the answer and the restart only.
    Connection c(server.port());
    REQUIRE(c.send_all(http_request_bytes("POST", "/api/v1/search?k=3", big_creature())));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (queue_depth(server.port()) != 1 && !c.readable_within(std::chrono::milliseconds(0)) &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(server.pid(), SIGTERM);
    auto reply = c.read_reply();
    CHECK(reply.status == 200);
    CHECK(json::parse(reply.body)["results"].size() == 3);
    CHECK(server.stop(0) == 0);  // signal 0: just reap
  }
  ServerProcess restarted(dir / "models.db", dir / "serve2.log", args);
  CHECK(restarted.log_text().find("(3 models") != std::string::npos);
  auto listed = json::parse(http_call(restarted.port(), "GET", "/api/v1/models").body);
  REQUIRE(listed["total"] == 3);
  for (std::size_t i = 0; i < names.size(); ++i) CHECK(listed["models"][i]["name"] == names[i]);
  auto similar = http_call(restarted.port(), "GET", "/api/v1/models/" + listed["models"][0]["id"].dump() + "/similar");
  CHECK(json::parse(similar.body)["results"].size() == 2);
}
