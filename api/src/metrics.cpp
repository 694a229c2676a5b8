#include "topomatch/api/metrics.hpp"

#include <cstdio>

namespace topomatch::api {

namespace {
std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

template <class Histogram, class Bounds>
void append_histogram(std::string& out, const std::string& metric, const std::string& labels,
                      const Histogram& histogram, const Bounds& bounds) {
  std::uint64_t cumulative = 0;
  const std::string prefix = metric + "_bucket{" + labels + (labels.empty() ? "" : ",") + "le=\"";
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    cumulative += histogram.buckets[i];
    out += prefix + number(bounds[i]) + "\"} " + std::to_string(cumulative) + "\n";
  }
  out += prefix + "+Inf\"} " + std::to_string(histogram.count) + "\n";
  const std::string braces = labels.empty() ? std::string{} : "{" + labels + "}";
  out += metric + "_sum" + braces + " " + number(histogram.sum) + "\n";
  out += metric + "_count" + braces + " " + std::to_string(histogram.count) + "\n";
}

void append_header(std::string& out, const char* metric, const char* type, const char* help) {
  out += std::string("# HELP ") + metric + " " + help + "\n# TYPE " + metric + " " + type + "\n";
}
}  // namespace

void Metrics::Histogram::observe(double seconds) noexcept {
  for (std::size_t i = 0; i < bucket_bounds.size(); ++i) {
    if (seconds <= bucket_bounds[i]) {
      ++buckets[i];
      break;
    }
  }
  ++count;
  sum += seconds;
}

void Metrics::record_request(std::string_view endpoint, unsigned status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{std::string(endpoint), status}];
  latency_[std::string(endpoint)].observe(seconds);
}

void Metrics::record_extraction(double seconds) {
  std::lock_guard lock(mutex_);
  extraction_.observe(seconds);
}

void Metrics::record_rejected() {
  std::lock_guard lock(mutex_);
  ++rejected_;
}

void Metrics::record_dropped(std::string_view endpoint) {
  std::lock_guard lock(mutex_);
  ++dropped_[std::string(endpoint)];
}

void Metrics::record_accept_failure(std::string_view reason) {
  std::lock_guard lock(mutex_);
  ++accept_failures_[std::string(reason)];
}

void Metrics::record_connection_limit_reached() {
  std::lock_guard lock(mutex_);
  ++limit_reached_;
}

void Metrics::record_idle_eviction() {
  std::lock_guard lock(mutex_);
  ++idle_evictions_;
}

void Metrics::set_connections(std::uint64_t open, std::uint64_t limit) {
  std::lock_guard lock(mutex_);
  connections_open_ = open;
  connections_limit_ = limit;
}

void Metrics::record_display_mesh(bool cached) {
  std::lock_guard lock(mutex_);
  ++display_meshes_[cached ? 1 : 0];
}

std::string Metrics::prometheus_text(std::uint64_t models_stored, std::uint64_t queue_depth) const {
  std::lock_guard lock(mutex_);
  std::string out;
  append_header(out, "topomatch_http_requests_total", "counter", "HTTP requests answered, by endpoint and status.");
  for (const auto& [key, count] : requests_) {
    out += "topomatch_http_requests_total{endpoint=\"" + key.first + "\",status=\"" + std::to_string(key.second) +
           "\"} " + std::to_string(count) + "\n";
  }
  append_header(out, "topomatch_http_request_duration_seconds", "histogram",
                "Time from request read to response written, by endpoint.");
  for (const auto& [endpoint, histogram] : latency_) {
    append_histogram(out, "topomatch_http_request_duration_seconds", "endpoint=\"" + endpoint + "\"", histogram,
                     bucket_bounds);
  }
  append_header(out, "topomatch_extraction_duration_seconds", "histogram",
                "Descriptor extraction time per uploaded mesh.");
  append_histogram(out, "topomatch_extraction_duration_seconds", "", extraction_, bucket_bounds);
  append_header(out, "topomatch_busy_rejections_total", "counter",
                "Requests answered 503 because the worker queue was full.");
  out += "topomatch_busy_rejections_total " + std::to_string(rejected_) + "\n";
  append_header(out, "topomatch_http_answers_dropped_total", "counter",
                "Answers not delivered because the client closed the connection first, by endpoint.");
  for (const auto& [endpoint, count] : dropped_) {
    out += "topomatch_http_answers_dropped_total{endpoint=\"" + endpoint + "\"} " + std::to_string(count) + "\n";
  }
  append_header(out, "topomatch_accept_failures_total", "counter",
                "Connections the listener could not accept, by errno (EMFILE: out of file descriptors).");
  for (const auto& [reason, count] : accept_failures_) {
    out += "topomatch_accept_failures_total{reason=\"" + reason + "\"} " + std::to_string(count) + "\n";
  }
  append_header(out, "topomatch_connection_limit_reached_total", "counter",
                "Times accepting paused because --max-connections were open.");
  out += "topomatch_connection_limit_reached_total " + std::to_string(limit_reached_) + "\n";
  append_header(out, "topomatch_idle_connections_evicted_total", "counter",
                "Idle keep-alive connections closed at the connection limit to let a new client in.");
  out += "topomatch_idle_connections_evicted_total " + std::to_string(idle_evictions_) + "\n";
  append_header(out, "topomatch_connections_open", "gauge", "Client connections open.");
  out += "topomatch_connections_open " + std::to_string(connections_open_) + "\n";
  append_header(out, "topomatch_connections_max", "gauge", "The connection limit (--max-connections).");
  out += "topomatch_connections_max " + std::to_string(connections_limit_) + "\n";
  append_header(out, "topomatch_display_meshes_total", "counter",
                "Display meshes of stored models answered, from the cache (hit) or read from the stored file (miss).");
  out += "topomatch_display_meshes_total{cache=\"hit\"} " + std::to_string(display_meshes_[1]) + "\n";
  out += "topomatch_display_meshes_total{cache=\"miss\"} " + std::to_string(display_meshes_[0]) + "\n";
  append_header(out, "topomatch_worker_queue_depth", "gauge", "Heavy requests queued or running on a worker.");
  out += "topomatch_worker_queue_depth " + std::to_string(queue_depth) + "\n";
  append_header(out, "topomatch_models_stored", "gauge", "Models in the index.");
  out += "topomatch_models_stored " + std::to_string(models_stored) + "\n";
  return out;
}

}  // namespace topomatch::api
