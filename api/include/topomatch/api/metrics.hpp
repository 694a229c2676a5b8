// Counters and latency histograms of the service, rendered in the Prometheus
// text exposition format (version 0.0.4) for GET /api/v1/metrics.
// Thread-safe: every member may be called from any thread.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

namespace topomatch::api {

class Metrics {
public:
  /// Upper bounds of the histogram buckets, in seconds (+Inf is implied).
  static constexpr std::array<double, 14> bucket_bounds{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                        0.1,    0.25,  0.5,    1.0,   2.5,  5.0,  10.0};

  /// One finished request: `endpoint` is a Route::name or "unmatched";
  /// `seconds` from the first byte read to the last byte written.
  void record_request(std::string_view endpoint, unsigned status, double seconds);
  /// One descriptor extraction (read + describe + D2), in seconds.
  void record_extraction(double seconds);
  /// One request refused with 503 because the worker queue was full.
  void record_rejected();
  /// One answer never delivered: the client closed the connection while its
  /// request was queued or running, or the write of the answer failed. Not
  /// counted in record_request, which counts answers sent.
  void record_dropped(std::string_view endpoint);
  /// One failed accept(); `reason` names the errno (EMFILE, ENFILE, ...).
  void record_accept_failure(std::string_view reason);
  /// The connection limit was reached: accepting paused until a connection closes.
  void record_connection_limit_reached();
  /// At the limit, an idle keep-alive connection was closed to make room.
  void record_idle_eviction();
  /// The connections open now and the most allowed (gauges).
  void set_connections(std::uint64_t open, std::uint64_t limit);
  /// One display mesh of a stored model answered, from the cache or read anew.
  void record_display_mesh(bool cached);

  /// The exposition text; `models_stored` and `queue_depth` become gauges.
  std::string prometheus_text(std::uint64_t models_stored, std::uint64_t queue_depth) const;

private:
  struct Histogram {
    std::array<std::uint64_t, bucket_bounds.size()> buckets{};  ///< non-cumulative counts
    std::uint64_t count = 0;
    double sum = 0.0;
    void observe(double seconds) noexcept;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, unsigned>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  Histogram extraction_;
  std::uint64_t rejected_ = 0;
  std::map<std::string, std::uint64_t> dropped_;
  std::map<std::string, std::uint64_t> accept_failures_;
  std::uint64_t limit_reached_ = 0;
  std::uint64_t idle_evictions_ = 0;
  std::uint64_t connections_open_ = 0;
  std::uint64_t connections_limit_ = 0;
  std::array<std::uint64_t, 2> display_meshes_{};  ///< read anew, from the cache
};

}  // namespace topomatch::api
