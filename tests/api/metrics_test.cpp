#include "topomatch/api/metrics.hpp"

#include <catch2/catch.hpp>

#include <thread>
#include <vector>

using namespace topomatch::api;

TEST_CASE("prometheus_text counts requests by endpoint and status", "[api][metrics]") {
  Metrics metrics;
  metrics.record_request("search", 200, 0.003);
  metrics.record_request("search", 200, 0.2);
  metrics.record_request("search", 415, 0.0001);
  metrics.record_extraction(0.7);
  metrics.record_rejected();
  std::string text = metrics.prometheus_text(12, 3);
  CHECK(text.find("topomatch_http_requests_total{endpoint=\"search\",status=\"200\"} 2\n") != std::string::npos);
  CHECK(text.find("topomatch_http_requests_total{endpoint=\"search\",status=\"415\"} 1\n") != std::string::npos);
  // Buckets are cumulative: 0.0001 and 0.003 are <= 0.005, all three <= +Inf.
  CHECK(text.find("topomatch_http_request_duration_seconds_bucket{endpoint=\"search\",le=\"0.005\"} 2\n") !=
        std::string::npos);
  CHECK(text.find("topomatch_http_request_duration_seconds_bucket{endpoint=\"search\",le=\"+Inf\"} 3\n") !=
        std::string::npos);
  CHECK(text.find("topomatch_http_request_duration_seconds_count{endpoint=\"search\"} 3\n") != std::string::npos);
  CHECK(text.find("topomatch_extraction_duration_seconds_bucket{le=\"0.5\"} 0\n") != std::string::npos);
  CHECK(text.find("topomatch_extraction_duration_seconds_bucket{le=\"1\"} 1\n") != std::string::npos);
  CHECK(text.find("topomatch_busy_rejections_total 1\n") != std::string::npos);
  CHECK(text.find("topomatch_worker_queue_depth 3\n") != std::string::npos);
  CHECK(text.find("topomatch_models_stored 12\n") != std::string::npos);
  CHECK(text.find("# TYPE topomatch_http_request_duration_seconds histogram\n") != std::string::npos);
}

TEST_CASE("prometheus_text counts dropped answers by endpoint, apart from answered requests", "[api][metrics]") {
  Metrics metrics;
  metrics.record_dropped("describe");
  metrics.record_dropped("describe");
  metrics.record_dropped("search");
  std::string text = metrics.prometheus_text(0, 0);
  CHECK(text.find("# TYPE topomatch_http_answers_dropped_total counter\n") != std::string::npos);
  CHECK(text.find("topomatch_http_answers_dropped_total{endpoint=\"describe\"} 2\n") != std::string::npos);
  CHECK(text.find("topomatch_http_answers_dropped_total{endpoint=\"search\"} 1\n") != std::string::npos);
  CHECK(text.find("topomatch_http_requests_total{") == std::string::npos);
}

TEST_CASE("Metrics may be recorded from many threads", "[api][metrics]") {
  Metrics metrics;
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) metrics.record_request("healthz", 200, 0.001);
    });
  }
  for (auto& t : threads) t.join();
  CHECK(metrics.prometheus_text(0, 0).find("status=\"200\"} 8000\n") != std::string::npos);
}

TEST_CASE("prometheus_text shows accept failures, limit pauses and open connections", "[api][metrics]") {
  Metrics metrics;
  metrics.record_accept_failure("EMFILE");
  metrics.record_accept_failure("EMFILE");
  metrics.record_accept_failure("ENFILE");
  metrics.record_connection_limit_reached();
  metrics.set_connections(7, 32);
  const std::string text = metrics.prometheus_text(0, 0);
  CHECK(text.find("# TYPE topomatch_accept_failures_total counter\n") != std::string::npos);
  CHECK(text.find("topomatch_accept_failures_total{reason=\"EMFILE\"} 2\n") != std::string::npos);
  CHECK(text.find("topomatch_accept_failures_total{reason=\"ENFILE\"} 1\n") != std::string::npos);
  CHECK(text.find("topomatch_connection_limit_reached_total 1\n") != std::string::npos);
  CHECK(text.find("topomatch_connections_open 7\n") != std::string::npos);
  CHECK(text.find("topomatch_connections_max 32\n") != std::string::npos);
}
