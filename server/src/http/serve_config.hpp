// How `topomatch serve` listens and runs: each setting with its flag and
// environment variable (docs/operations.md lists them); the defaults here are
// the only copy. The body limit is the api Service's (ServiceOptions).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace topomatch::http {

struct ServeConfig {
  std::string host = "127.0.0.1";       ///< --host, TOPOMATCH_HOST
  std::uint16_t port = 8080;            ///< --port, TOPOMATCH_PORT; 0 = any free port (logged)
  unsigned io_threads = 2;              ///< --io-threads, TOPOMATCH_IO_THREADS: socket reads and writes, cheap endpoints
  unsigned workers = 0;                 ///< --threads, TOPOMATCH_THREADS: extraction/ranking workers; 0 = hardware concurrency
  std::size_t queue_capacity = 64;      ///< --queue, TOPOMATCH_QUEUE: heavy requests waiting in each lane; more get 503
  /// --fast-workers, TOPOMATCH_FAST_WORKERS: threads beside the workers that
  /// take only requests that read no mesh (searches by stored id), so that
  /// those never wait behind uploads.
  unsigned fast_workers = 1;
  /// --max-body-memory, TOPOMATCH_MAX_BODY_MEMORY: bytes of request bodies
  /// held at once over every connection (read, queued or handled); a body
  /// past it is 503 busy before it is read (BodyBudget).
  std::size_t max_body_memory = std::size_t{1} << 30;
  std::uint32_t max_header_bytes = 16 * 1024;  ///< request line plus headers; more is 431 (no big cookies here)
  std::size_t max_header_count = 64;           ///< header fields per request; more is 431
  /// --max-connections, TOPOMATCH_MAX_CONNECTIONS: client connections open at
  /// once; at the limit the listener stops accepting (new clients wait in the
  /// kernel's backlog) until one closes. 0 = derived from the descriptor limit
  /// (default_max_connections), so that sockets never use up the descriptors
  /// SQLite and the server itself need.
  std::size_t max_connections = 0;
  /// After an accept failure for want of resources (EMFILE, ENFILE, ENOBUFS,
  /// ENOMEM) the listener waits this long before the next attempt, doubling
  /// up to accept_backoff_max while the failures go on; a failing accept is
  /// never retried at once, which would spin a core.
  std::chrono::milliseconds accept_backoff_min{10};
  std::chrono::milliseconds accept_backoff_max{1000};
  /// Accept failures are logged once per interval, with their count.
  std::chrono::milliseconds accept_log_interval{10'000};
  /// Whole request (headers and body) from its first byte; a slower client gets 408.
  std::chrono::milliseconds read_timeout{30'000};
  /// Keep-alive connection waiting for its next request; then it is closed.
  std::chrono::milliseconds idle_timeout{60'000};
  /// Writing one response; a client that does not read is dropped.
  std::chrono::milliseconds write_timeout{30'000};
  /// After SIGINT/SIGTERM, how long requests in flight may take before exit.
  std::chrono::milliseconds shutdown_timeout{30'000};
};

/// The connection limit for a soft descriptor limit of `descriptor_limit`: the
/// limit less a reserve of a quarter of it (at least 32) for the database
/// files, the log, the listener and the event loop; at least 1.
std::size_t default_max_connections(std::uint64_t descriptor_limit);

}  // namespace topomatch::http
