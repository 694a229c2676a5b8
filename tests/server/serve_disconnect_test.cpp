// A client that closes its connection while its upload waits for or runs on a
// worker: the answer is dropped without an error line, a queued job is not
// extracted at all, the worker is free for the next request, and
// topomatch_http_answers_dropped_total counts each one.
#include "serve_support.hpp"

using namespace topomatch;
using namespace topomatch::testing;

namespace {

std::string describe_request(const std::string& mesh) {
  return http_request_bytes("POST", "/api/v1/describe", mesh, {{"Content-Type", "model/x-off"}});
}

/// The value of the metric line that starts with `series` (name and labels), or -1 when absent.
double metric_value(int port, const std::string& series) {
  const std::string text = http_call(port, "GET", "/api/v1/metrics").body;
  std::size_t at = 0;
  while ((at = text.find(series, at)) != std::string::npos) {
    const bool line_start = at == 0 || text[at - 1] == '\n';
    at += series.size();
    if (line_start && at < text.size() && text[at] == ' ') return std::stod(text.substr(at + 1));
  }
  return -1;
}

/// Polls `series` until it equals `want` or 20 s pass; the last value seen.
double metric_reaching(int port, const std::string& series, double want) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  double value = metric_value(port, series);
  while (value != want && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    value = metric_value(port, series);
  }
  return value;
}

const std::string& big_mesh() {
  static const std::string bytes = generated_off(ShapeKind::creature, 2, 20000);
  return bytes;
}

const std::string closed_series = "topomatch_http_answers_dropped_total{endpoint=\"describe\"}";
const std::string extractions_series = "topomatch_extraction_duration_seconds_count";
const std::string depth_series = "topomatch_worker_queue_depth";
const std::string answered_series = "topomatch_http_requests_total{endpoint=\"describe\",status=\"200\"}";

}  // namespace

TEST_CASE("serve: a client that closes while its 5k upload is described is dropped quietly and counted",
          "[server][serve][disconnect]") {
  TempDir dir;
  write_file(dir / "token", "let-me-in");  // admin on, so that start-up logs no warning either
  ServerProcess server(dir / "models.db", dir / "serve.log",
                       {"--threads", "1", "--queue", "4", "--admin-token-file", (dir / "token").string()});
  const int port = server.port();
  const std::string mesh = generated_off(ShapeKind::creature, 1, 5000);
  int delivered = 0;  // describe answers that reached a client

  SECTION("closing right after sending") {
    {
      Connection client(port);
      REQUIRE(client.send_all(describe_request(mesh)));
    }  // closed without reading
    CHECK(metric_reaching(port, closed_series, 1) == 1);
    // Whether the worker had started the job when the close was seen is a
    // race; either way the slot is free again and nothing was answered.
    CHECK(metric_reaching(port, depth_series, 0) == 0);
    CHECK(metric_value(port, extractions_series) <= 1);
  }

  SECTION("closing while the extraction runs") {
    {
      Connection client(port);
      REQUIRE(client.send_all(describe_request(big_mesh())));
      // The gauge counts the job from the moment it is queued. The idle worker
      // takes it at once, unless a loaded machine leaves the worker thread
      // unscheduled until after the close: the job is then skipped, as in the
      // next section, which is right too. No pause instead: the extraction
      // (~120 ms unloaded) would then often end before the close.
      REQUIRE(metric_reaching(port, depth_series, 1) == 1);
    }
    CHECK(metric_reaching(port, closed_series, 1) == 1);
    CHECK(metric_reaching(port, depth_series, 0) == 0);  // the job ended (or was skipped)
    // The extraction under way stops at its next budget check (the client's
    // close cancels it), and nothing is answered (the log check below: no 200
    // for it).
    const double extractions = metric_value(port, extractions_series);
    CHECK((extractions == 0 || extractions == 1));
    if (extractions == 0) WARN("the worker had not taken the job when the client left: it was skipped, not dropped");
  }

  SECTION("closing while the job waits in the queue") {
    // A connected client keeps the single worker busy with a bigger mesh...
    const std::string& big = big_mesh();
    Connection holder(port);
    REQUIRE(holder.send_all(describe_request(big)));
    REQUIRE(metric_reaching(port, depth_series, 1) == 1);  // on the worker, not still being read
    // ...while two clients queue 5k uploads behind it and go away.
    for (int i = 0; i < 2; ++i) {
      Connection client(port);
      REQUIRE(client.send_all(describe_request(mesh)));
    }
    CHECK(metric_reaching(port, closed_series, 2) == 2);
    CHECK(holder.read_reply().status == 200);
    ++delivered;
    // Only the holder's mesh was extracted: the abandoned jobs left the queue unrun.
    CHECK(metric_reaching(port, extractions_series, 1) == 1);
  }

  // The worker is free again and the queue empty.
  CHECK(metric_reaching(port, depth_series, 0) == 0);
  auto reply = http_call(port, "POST", "/api/v1/describe", mesh, {{"Content-Type", "model/x-off"}});
  CHECK(reply.status == 200);
  ++delivered;
  // The log line is written once the answer is, which the client may see first.
  CHECK(metric_reaching(port, answered_series, delivered) == delivered);
  const std::string log = server.log_text();
  INFO(log);
  // No error or warning for a client's own choice, and no "200" for an answer nobody received.
  CHECK(log.find(" error ") == std::string::npos);
  CHECK(log.find(" warning ") == std::string::npos);
  CHECK(occurrences(log, "client closed the connection") >= 1);
  CHECK(occurrences(log, "POST /api/v1/describe 200") == static_cast<std::size_t>(delivered));
  CHECK(server.stop() == 0);
}

// The watcher must tell a client's close from a readiness event that outlived
// the bytes it announced: a body arriving in many segments leaves such events
// behind (the session has read the bytes before the reactor hands the event
// over), and one that reached the watcher used to drop a live client's job and
// close its connection (the flaky `serve_load` failure).
TEST_CASE("serve: uploads arriving in many small segments on keep-alive connections are all answered",
          "[server][serve][disconnect]") {
  TempDir dir;
  ServerProcess server(dir / "models.db", dir / "serve.log", {"--threads", "2"});
  const int port = server.port();
  constexpr int clients = 8;
  constexpr int requests = 16;
  constexpr std::size_t piece = 2048;
  const std::string mesh = generated_off(ShapeKind::creature, 3, 500);

  std::vector<int> answered(clients, 0);
  std::vector<std::string> first_error(clients);
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i) {
    threads.emplace_back([&, i] {
      Connection c(port);
      const std::string request =
          http_request_bytes("POST", "/api/v1/describe", mesh, {{"Content-Type", "model/x-off"}}, true);
      for (int r = 0; r < requests; ++r) {
        for (std::size_t at = 0; at < request.size(); at += piece) {
          if (!c.send_all(std::string_view(request).substr(at, piece))) break;
        }
        auto reply = c.read_reply();
        if (reply.status != 200) {
          first_error[i] = "request " + std::to_string(r) + ": " + std::to_string(reply.status) + " " +
                           reply.body.substr(0, 200);
          return;
        }
        ++answered[i];
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < clients; ++i) {
    INFO("client " << i << ": " << first_error[i]);
    CHECK(answered[i] == requests);
  }
  CHECK(metric_value(port, closed_series) <= 0);
  const std::string log = server.log_text();
  CHECK(occurrences(log, "client closed the connection") == 0);
  CHECK(server.stop() == 0);
}
