// The Beast side of `topomatch serve`, in the shape of Beast's
// advanced_server example: a listener that accepts, and one session per
// connection that owns its read/write cycle, limits and timeouts. Requests go
// to api::Service::handle_request; heavy ones through the WorkerPool.
#pragma once

#include "serve_config.hpp"
#include "body_budget.hpp"
#include "topomatch/base/worker_pool.hpp"

#include "topomatch/api/service.hpp"
#include "topomatch/base/error.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace topomatch::http {

class Session;

/// The count of open connections, shared by the listener and its sessions.
/// Held by shared_ptr: a session may be destroyed after the server (an
/// io_context stopped with its handlers still pending destroys them last).
class ConnectionSlots {
public:
  ConnectionSlots(std::size_t limit, api::Metrics& metrics);
  /// One more connection open.
  void take();
  /// One connection closed; calls the release callback, if any, under the lock.
  void release();
  std::size_t open() const;
  std::size_t limit() const noexcept { return limit_; }
  /// Called after each release (the listener resumes accepting); empty: nothing.
  void on_release(std::function<void()> callback);

private:
  mutable std::mutex mutex_;
  std::size_t open_ = 0;
  const std::size_t limit_;
  api::Metrics& metrics_;  ///< the Service's, which outlives the io_context
  std::function<void()> on_release_;
};

/// What every session of one server shares. Everything must outlive the sessions.
struct SessionContext {
  api::Service& service;
  WorkerPool& pool;
  BodyBudget& bodies;
  const ServeConfig& config;
  const std::atomic<bool>& stopping;  ///< the server is shutting down: no keep-alive, no new request
};

class HttpServer {
public:
  /// Everything passed must outlive the server.
  HttpServer(boost::asio::io_context& io, api::Service& service, WorkerPool& pool, const ServeConfig& config);
  ~HttpServer();

  /// Binds host:port and starts accepting. Errors: io_error (bad address, port in use).
  Expected<boost::asio::ip::tcp::endpoint> listen();

  /// Stops accepting and closes idle connections; requests being read, run or
  /// written finish first (each within its timeout). Thread-safe.
  void stop();

  /// Open connections (for the shutdown wait).
  std::size_t open_sessions();
  /// The connection limit in force (config's, or the derived default).
  std::size_t max_connections() const noexcept { return slots_->limit(); }

private:
  // All of these run on the acceptor's strand.
  void accept();
  void accept_next();
  void on_accept_error(const boost::system::error_code& ec);
  void track(const std::shared_ptr<Session>& session);
  /// Asks the connection idle the longest (and at least idle_eviction_age)
  /// to close, if any.
  void evict_longest_idle();
  /// evict_longest_idle now and every 500 ms while accepting is paused.
  void evict_while_paused();

  boost::asio::io_context& io_;
  const ServeConfig& config_;
  std::atomic<bool> stopping_{false};
  BodyBudget bodies_;
  SessionContext context_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer accept_timer_;
  boost::asio::steady_timer evict_timer_;  ///< evict_while_paused's
  std::shared_ptr<ConnectionSlots> slots_;
  bool accept_paused_ = false;  ///< at the connection limit: no accept pending
  std::chrono::milliseconds backoff_{0};
  /// Accept failures and limit pauses not yet logged, and when each was last logged.
  std::uint64_t unlogged_failures_ = 0, unlogged_pauses_ = 0;
  std::optional<std::chrono::steady_clock::time_point> failure_logged_, pause_logged_;
  std::mutex sessions_mutex_;
  std::vector<std::weak_ptr<Session>> sessions_;
};

}  // namespace topomatch::http
