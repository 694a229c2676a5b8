// The listener of `topomatch serve`: accepts within the connection limit,
// makes room by closing the longest-idle connection, and starts a Session
// (http_session.hpp) per connection.
#include "http_server.hpp"

#include "http_session.hpp"

#include "topomatch/api/http_error.hpp"
#include "topomatch/api/request_head.hpp"
#include "topomatch/base/ms_since.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <spdlog/spdlog.h>

#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

namespace topomatch::http {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = net::ip::tcp;

/// How long a connection must have waited for a request before it may be
/// closed to make room at the connection limit: longer than a keep-alive
/// client's pause between two requests.
constexpr std::chrono::milliseconds idle_eviction_age{2000};

ConnectionSlots::ConnectionSlots(std::size_t limit, api::Metrics& metrics) : limit_(limit), metrics_(metrics) {
  metrics_.set_connections(0, limit_);
}

void ConnectionSlots::take() {
  std::lock_guard lock(mutex_);
  ++open_;
  metrics_.set_connections(open_, limit_);
}

void ConnectionSlots::release() {
  std::lock_guard lock(mutex_);
  --open_;
  metrics_.set_connections(open_, limit_);
  if (on_release_) on_release_();
}

std::size_t ConnectionSlots::open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

void ConnectionSlots::on_release(std::function<void()> callback) {
  std::lock_guard lock(mutex_);
  on_release_ = std::move(callback);
}

namespace {
/// Accept failures that say the process or the system is out of something:
/// retrying at once fails the same way, as fast as the loop can go.
bool out_of_resources(const beast::error_code& ec) {
  if (ec.category() != beast::system_category()) return false;
  return ec.value() == EMFILE || ec.value() == ENFILE || ec.value() == ENOBUFS || ec.value() == ENOMEM;
}

std::string reason_of(const beast::error_code& ec) {
  if (ec.category() == beast::system_category()) {
    if (const char* name = ::strerrorname_np(ec.value())) return name;
  }
  return "other";
}

bool due(const std::optional<std::chrono::steady_clock::time_point>& last, std::chrono::milliseconds interval) {
  return !last || std::chrono::steady_clock::now() - *last >= interval;
}
}  // namespace

HttpServer::HttpServer(net::io_context& io, api::Service& service, WorkerPool& pool, const ServeConfig& config)
    : io_(io),
      config_(config),
      bodies_(config.max_body_memory),
      context_{service, pool, bodies_, config, stopping_},
      acceptor_(net::make_strand(io)),
      accept_timer_(acceptor_.get_executor()),
      evict_timer_(acceptor_.get_executor()),
      slots_(std::make_shared<ConnectionSlots>(std::max<std::size_t>(1, config.max_connections), service.metrics())) {
  service.set_queue_depth([&pool] { return static_cast<std::uint64_t>(pool.depth()); });
  // A closed connection frees a slot: resume accepting if the limit had paused it.
  slots_->on_release([this] {
    net::post(acceptor_.get_executor(), [this] {
      if (!accept_paused_ || stopping_ || !acceptor_.is_open()) return;
      accept_paused_ = false;
      accept();
    });
  });
}

HttpServer::~HttpServer() { slots_->on_release(nullptr); }

Expected<tcp::endpoint> HttpServer::listen() {
  beast::error_code ec;
  auto address = net::ip::make_address(config_.host, ec);
  if (ec) return make_error(ErrorCode::bad_parameter, "--host '" + config_.host + "' is not an IP address");
  tcp::endpoint endpoint{address, config_.port};
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    return make_error(ErrorCode::io_error,
                      "cannot listen on " + config_.host + ":" + std::to_string(config_.port) + ": " + ec.message());
  }
  auto bound = acceptor_.local_endpoint(ec);
  net::dispatch(acceptor_.get_executor(), [this] { accept(); });
  return bound;
}

void HttpServer::accept() {
  acceptor_.async_accept(net::make_strand(io_), [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
    if (ec) return on_accept_error(ec);
    if (unlogged_failures_ > 0 && due(failure_logged_, config_.accept_log_interval)) {
      spdlog::warn("accepting again, after {} failed accept(s) since the last such line", unlogged_failures_);
      unlogged_failures_ = 0;
      failure_logged_ = std::chrono::steady_clock::now();
    }
    backoff_ = std::chrono::milliseconds{0};
    slots_->take();
    auto session = std::make_shared<Session>(std::move(socket), context_, slots_);
    track(session);
    session->run();
    accept_next();
  });
}

// At the limit, no accept is pending: new connections wait in the kernel's
// backlog, costing nothing here, until a session ends and frees its slot.
void HttpServer::accept_next() {
  if (stopping_) return;
  if (slots_->open() < slots_->limit()) return accept();
  accept_paused_ = true;
  context_.service.metrics().record_connection_limit_reached();
  ++unlogged_pauses_;
  if (due(pause_logged_, config_.accept_log_interval)) {
    spdlog::warn("connection limit of {} reached {} time(s) since the last such line: not accepting until a "
                 "connection closes; connections idle for {} ms or more are closed to make room (--max-connections)",
                 slots_->limit(), unlogged_pauses_, idle_eviction_age.count());
    unlogged_pauses_ = 0;
    pause_logged_ = std::chrono::steady_clock::now();
  }
  evict_while_paused();
}

// Failing accepts are retried after a pause, never at once, and logged at
// most once per interval with their count: out of descriptors, the listening
// socket stays readable, and an immediate retry would spin a core and write
// a line per attempt.
void HttpServer::on_accept_error(const beast::error_code& ec) {
  context_.service.metrics().record_accept_failure(reason_of(ec));
  if (out_of_resources(ec)) {
    backoff_ = std::clamp(backoff_ * 2, config_.accept_backoff_min, config_.accept_backoff_max);
  } else {
    backoff_ = config_.accept_backoff_min;
  }
  ++unlogged_failures_;
  if (due(failure_logged_, config_.accept_log_interval)) {
    spdlog::warn("accept failed: {} ({}); {} failure(s) since the last such line; retrying in {} ms, and backing "
                 "off while it fails",
                 ec.message(), reason_of(ec), unlogged_failures_, backoff_.count());
    unlogged_failures_ = 0;
    failure_logged_ = std::chrono::steady_clock::now();
  }
  accept_timer_.expires_after(backoff_);
  accept_timer_.async_wait([this](beast::error_code wait_ec) {
    if (wait_ec || stopping_ || !acceptor_.is_open()) return;
    accept();
  });
}

// At the limit, a connection that has only waited for its next request for
// idle_eviction_age gives way, the longest waiting first (as nginx reuses
// keep-alive connections), so that silent connections cannot lock clients
// out for the whole idle timeout; its close frees the slot, which resumes
// accepting. Connections reading, running or writing a request, or with a
// request's first bytes already here, are never closed for this. Checked
// again every 500 ms while the listener stays paused.
void HttpServer::evict_while_paused() {
  if (!accept_paused_ || stopping_) return;
  evict_longest_idle();
  evict_timer_.expires_after(std::chrono::milliseconds(500));
  evict_timer_.async_wait([this](beast::error_code ec) {
    if (!ec) evict_while_paused();
  });
}

void HttpServer::evict_longest_idle() {
  std::shared_ptr<Session> oldest;
  std::chrono::steady_clock::time_point since;
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(sessions_mutex_);
    for (const auto& weak : sessions_) {
      auto session = weak.lock();
      if (!session) continue;
      const auto idle = session->idle_since();
      if (idle && now - *idle >= idle_eviction_age && (!oldest || *idle < since)) {
        oldest = std::move(session);
        since = *idle;
      }
    }
  }
  if (oldest) net::post(oldest->executor(), [oldest] { oldest->evict_if_idle(idle_eviction_age); });
}

void HttpServer::track(const std::shared_ptr<Session>& session) {
  std::lock_guard lock(sessions_mutex_);
  std::erase_if(sessions_, [](const auto& weak) { return weak.expired(); });
  sessions_.push_back(session);
}

std::size_t HttpServer::open_sessions() {
  std::lock_guard lock(sessions_mutex_);
  std::erase_if(sessions_, [](const auto& weak) { return weak.expired(); });
  return sessions_.size();
}

void HttpServer::stop() {
  if (stopping_.exchange(true)) return;
  net::post(acceptor_.get_executor(), [this] {
    beast::error_code ignored;
    acceptor_.close(ignored);
    accept_timer_.cancel();
    evict_timer_.cancel();
  });
  std::lock_guard lock(sessions_mutex_);
  for (auto& weak : sessions_) {
    if (auto session = weak.lock()) {
      net::post(session->executor(), [session] { session->on_stop(); });
    }
  }
}

}  // namespace topomatch::http
