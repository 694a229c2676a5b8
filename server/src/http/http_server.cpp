// The session reads a request, hands it to the api layer (on the worker pool
// when heavy) and writes the answer, with every wait bounded by a timer.
#include "http_server.hpp"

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

class Session : public std::enable_shared_from_this<Session> {
public:
  /// `slots` has counted this connection already; the session releases it when destroyed.
  Session(tcp::socket socket, const SessionContext& context, std::shared_ptr<ConnectionSlots> slots)
      : socket_(std::move(socket)), timer_(socket_.get_executor()), context_(context), config_(context.config),
        slots_(std::move(slots)) {}
  ~Session() {
    // The socket closes first, so that the descriptor is free when the listener resumes.
    beast::error_code ignored;
    socket_.close(ignored);
    slots_->release();
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void run() {
    net::dispatch(socket_.get_executor(), [self = shared_from_this()] { self->wait_for_request(); });
  }

  /// Called on the session's strand when the server stops.
  void on_stop() {
    stopping_ = true;
    if (phase_ == Phase::idle) close();
  }

  /// Called on the session's strand: closes the connection if it has waited
  /// for a request for at least `min_idle` and none has begun to arrive (the
  /// listener needs its slot). A request whose bytes are here is read.
  void evict_if_idle(std::chrono::milliseconds min_idle) {
    if (phase_ != Phase::idle) return;
    const auto since = idle_since();
    if (!since || std::chrono::steady_clock::now() - *since < min_idle) return;
    if (buffer_.size() > 0 || readable_state() == Readable::bytes) return;
    context_.service.metrics().record_idle_eviction();
    close();
  }

  /// Since when (steady clock) this connection waits for a request, or
  /// nullopt while it reads, runs or writes one. Any thread.
  std::optional<std::chrono::steady_clock::time_point> idle_since() const {
    const auto ticks = idle_since_.load(std::memory_order_relaxed);
    if (ticks < 0) return std::nullopt;
    return std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(ticks));
  }

  net::any_io_executor executor() { return socket_.get_executor(); }

private:
  enum class Phase { idle, reading, running, writing, closed };

  // Every timer expiry carries the generation it was armed for, so an expiry
  // that raced with a re-arm is ignored.
  void arm(std::chrono::milliseconds after) {
    ++timer_generation_;
    timer_.expires_after(after);
    timer_.async_wait([self = shared_from_this(), generation = timer_generation_](beast::error_code ec) {
      if (ec || generation != self->timer_generation_) return;
      self->on_timeout();
    });
  }

  void disarm() {
    ++timer_generation_;
    timer_.cancel();
  }

  void on_timeout() {
    if (phase_ == Phase::reading) {
      // Cancelling (not closing) lets the read handler still send its 408.
      timed_out_ = true;
      beast::error_code ignored;
      socket_.cancel(ignored);
    } else if (phase_ == Phase::idle || phase_ == Phase::writing) {
      close();
    }
  }

  void wait_for_request() {
    if (stopping_ || context_.stopping) return close();
    if (buffer_.size() > 0) return begin_read();  // a pipelined request is already here
    phase_ = Phase::idle;
    idle_since_.store(std::chrono::steady_clock::now().time_since_epoch().count(), std::memory_order_relaxed);
    arm(config_.idle_timeout);
    await_request();
  }

  // The idle timer stays armed across a stale readiness event, so a client
  // still gets the whole idle timeout and no more.
  void await_request() {
    socket_.async_wait(tcp::socket::wait_read, [self = shared_from_this()](beast::error_code ec) {
      if (ec || self->phase_ != Phase::idle) return self->close();
      switch (self->readable_state()) {
        case Readable::bytes: return self->begin_read();
        case Readable::closed: return self->close();
        case Readable::nothing: return self->await_request();
      }
    });
  }

  enum class Readable { bytes, closed, nothing };

  /// What the socket holds after a read-readiness event: bytes, the client's
  /// close (FIN or reset), or nothing at all. The last is common: Asio's
  /// reactor completes whichever waits are queued by the time it processes
  /// an event from epoll, not when epoll reported it, so the event for a
  /// body's last segment, whose bytes a read has consumed meanwhile, can
  /// complete a wait registered after that read. Peeking tells the three apart
  /// without taking a byte; ::recv rather than socket_.receive because
  /// Asio's synchronous receive waits when there is nothing to read.
  Readable readable_state() {
    char byte = 0;
    const auto n = ::recv(socket_.native_handle(), &byte, 1, MSG_PEEK | MSG_DONTWAIT);
    if (n > 0) return Readable::bytes;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return Readable::nothing;
    return Readable::closed;
  }

  void begin_read() {
    ++request_number_;
    phase_ = Phase::reading;
    idle_since_.store(-1, std::memory_order_relaxed);
    timed_out_ = false;
    start_ = Clock::now();
    arm(config_.read_timeout);
    read_head();
  }

  // Beast unfolds obsolete line folding and acts on some transfer codings
  // it cannot decode (gzip alone: no body at all, so the body is read as the
  // next request), so the raw head is checked before Beast parses it:
  // the buffer is filled until it holds the whole head, or more than the
  // header limit, which Beast then refuses with 431.
  void read_head() {
    const std::string_view bytes(static_cast<const char*>(buffer_.data().data()), buffer_.size());
    if (const auto end = bytes.find("\r\n\r\n"); end != std::string_view::npos) {
      if (auto error = api::framing_error(bytes.substr(0, end + 2))) {
        // Named in the log line and counted per route like any other refusal.
        const std::string_view line = bytes.substr(0, bytes.find("\r\n"));
        const auto space = line.find(' ');
        method_ = std::string(line.substr(0, std::min<std::size_t>(space, 32)));
        if (space != std::string_view::npos) {
          const std::string_view rest = line.substr(space + 1);
          target_ = std::string(rest.substr(0, std::min<std::size_t>(rest.find(' '), 2048)));
        }
        endpoint_ = api::classify(method_, target_).endpoint;
        disarm();
        return send(api::error_response(*error), true);
      }
      return parse_head();
    }
    if (bytes.size() > config_.max_header_bytes) return parse_head();
    const std::size_t room = std::max<std::size_t>(1024, config_.max_header_bytes + 4 - bytes.size());
    socket_.async_read_some(buffer_.prepare(std::min<std::size_t>(room, 16 * 1024)),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              if (ec) return self->fail_read(ec);
                              self->buffer_.commit(n);
                              self->read_head();
                            });
  }

  void parse_head() {
    parser_.emplace();
    parser_->header_limit(config_.max_header_bytes);
    parser_->body_limit(context_.service.options().max_body_bytes);
    bhttp::async_read_header(socket_, buffer_, *parser_,
                            [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  /// The answer to a read that failed, or nullopt when the connection just ends quietly.
  std::optional<Error> read_error(beast::error_code ec) const {
    if (timed_out_) {
      return Error{ErrorCode::timeout, "request not received within " +
                                           std::to_string(config_.read_timeout.count()) + " ms"};
    }
    if (ec == bhttp::error::end_of_stream || ec == net::error::eof || ec == net::error::connection_reset ||
        ec == net::error::operation_aborted || ec == bhttp::error::partial_message) {
      return std::nullopt;
    }
    if (ec == bhttp::error::body_limit) {
      return Error{ErrorCode::body_too_large, "request body is over the limit of " +
                                                  std::to_string(context_.service.options().max_body_bytes) + " bytes"};
    }
    if (ec == bhttp::error::header_limit) {
      return Error{ErrorCode::headers_too_large,
                   "request headers are over the limit of " + std::to_string(config_.max_header_bytes) + " bytes"};
    }
    return Error{ErrorCode::bad_parameter, "malformed HTTP request: " + ec.message()};
  }

  void fail_read(beast::error_code ec) {
    disarm();
    if (auto error = read_error(ec)) return send(api::error_response(*error), true);
    close();
  }

  void on_header(beast::error_code ec) {
    if (ec) return fail_read(ec);
    const auto& header = parser_->get();
    method_ = std::string(header.method_string());
    target_ = std::string(header.target());
    endpoint_ = api::classify(method_, target_).endpoint;  // so refusals below are counted per route
    auto field_count = static_cast<std::size_t>(std::distance(header.begin(), header.end()));
    if (field_count > config_.max_header_count) {
      disarm();
      return send(api::error_response(Error{ErrorCode::headers_too_large,
                                            "more than " + std::to_string(config_.max_header_count) +
                                                " header fields"}),
                  true);
    }
    if (beast::iequals(header[bhttp::field::expect], "100-continue")) {
      continue_.emplace(bhttp::status::continue_, header.version());
      return bhttp::async_write(socket_, *continue_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return self->close();
        self->read_body();
      });
    }
    read_body();
  }

  void read_body() {
    bhttp::async_read(socket_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_body(ec); });
  }

  void on_body(beast::error_code ec) {
    if (ec) return fail_read(ec);
    disarm();
    auto message = parser_->release();
    parser_.reset();
    keep_alive_ = message.keep_alive();
    api::Request request;
    request.method = method_;
    request.target = target_;
    for (const auto& field : message) {
      request.headers.push_back({std::string(field.name_string()), std::string(field.value())});
    }
    request.body = std::move(message.body());

    auto kind = api::classify(request.method, request.target);
    phase_ = Phase::running;
    if (!kind.heavy) return send(context_.service.handle_request(request), false);

    abandoned_ = std::make_shared<std::atomic<bool>>(false);
    // The work guard keeps io_context::run() alive while the job is away, so a
    // shutdown waits for it instead of dropping its answer. A job whose client
    // has gone before a worker took it is not run: nobody would read the answer.
    auto job = [self = shared_from_this(), guard = net::make_work_guard(socket_.get_executor()),
                request = std::move(request), abandoned = abandoned_]() mutable {
      if (abandoned->load()) return;
      auto response = self->context_.service.handle_request(request);
      net::post(self->socket_.get_executor(), [self, response = std::move(response)]() mutable {
        self->send(std::move(response), false);
      });
    };
    if (!context_.pool.try_submit(std::move(job))) {
      context_.service.metrics().record_rejected();
      return send(api::error_response(Error{ErrorCode::busy, "the extraction queue is full; retry later"}), true);
    }
    watch_for_close();
  }

  // While its job is queued or running, the connection should carry nothing:
  // the client's FIN (or a reset) means it has gone. A readiness event alone
  // proves nothing (see readable_state), so a stale one only re-arms the
  // watch. A client that pipelines its next request is still there, and is
  // not watched further. A client that half-closes (shutdown of its sending
  // side) and still waits for the answer is taken for gone too: HTTP/1.1
  // clients do not do that.
  void watch_for_close() {
    socket_.async_wait(tcp::socket::wait_read,
                       [self = shared_from_this(), request = request_number_](beast::error_code ec) {
                         if (self->phase_ != Phase::running || request != self->request_number_) return;
                         if (ec) return self->abandon();
                         switch (self->readable_state()) {
                           case Readable::bytes: return;
                           case Readable::closed: return self->abandon();
                           case Readable::nothing: return self->watch_for_close();
                         }
                       });
  }

  /// The client left before its answer: skip the job if it has not started,
  /// drop its answer if it has, and close. The worker cannot be interrupted
  /// mid-extraction (core has no cancellation point), so a running job ends first.
  void abandon() {
    abandoned_->store(true);
    const double ms = ms_since(start_);
    spdlog::info("{} {} client closed the connection before the answer; dropped after {:.1f}ms", method_, path(), ms);
    context_.service.metrics().record_dropped(endpoint_);
    close();
  }

  std::string_view path() const {
    auto path = std::string_view(target_).substr(0, target_.find('?'));
    return path.empty() ? "-" : path;
  }

  void send(api::Response answer, bool close_after) {
    if (phase_ == Phase::closed) return;
    phase_ = Phase::writing;
    response_.emplace(static_cast<bhttp::status>(answer.status), 11);
    response_->set(bhttp::field::server, "topomatch");
    if (!answer.content_type.empty()) response_->set(bhttp::field::content_type, answer.content_type);
    for (auto& header : answer.headers) response_->set(header.name, header.value);
    response_->body() = std::move(answer.body);
    keep_alive_ = keep_alive_ && !close_after && !stopping_ && !context_.stopping;
    response_->keep_alive(keep_alive_);
    // A 304 has no body and must not announce one (Content-Length would be
    // the 200's, which we do not compute).
    if (answer.status != 304 && method_ == "HEAD") {
      // The headers a GET would get, Content-Length included, and no body.
      response_->content_length(response_->body().size());
      response_->body().clear();
    } else if (answer.status != 304) {
      response_->prepare_payload();
    }
    status_ = answer.status;
    arm(config_.write_timeout);
    bhttp::async_write(socket_, *response_, [self = shared_from_this()](beast::error_code ec, std::size_t bytes) {
      self->on_write(ec, bytes);
    });
  }

  void on_write(beast::error_code ec, std::size_t bytes) {
    disarm();
    const double seconds = ms_since(start_) / 1000.0;
    const std::string_view method = method_.empty() ? "-" : std::string_view(method_);
    if (ec) {
      // The client reset the connection or stopped reading (write timeout): its choice, not a server error.
      spdlog::info("{} {} {} answer not delivered: {} ({:.1f}ms)", method, path(), status_, ec.message(),
                   seconds * 1000.0);
      context_.service.metrics().record_dropped(endpoint_);
    } else {
      // A 5xx is the server's failure, which an operator must see among the info lines.
      const auto level = status_ >= 500 ? spdlog::level::err : spdlog::level::info;
      spdlog::log(level, "{} {} {} {} {:.1f}ms", method, path(), status_, bytes, seconds * 1000.0);
      context_.service.metrics().record_request(endpoint_, status_, seconds);
    }
    response_.reset();
    method_.clear();
    target_.clear();
    endpoint_ = "unmatched";
    if (ec || !keep_alive_) return close();
    wait_for_request();
  }

  void close() {
    if (phase_ == Phase::closed) return;
    phase_ = Phase::closed;
    idle_since_.store(-1, std::memory_order_relaxed);
    disarm();
    beast::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_send, ignored);
    socket_.close(ignored);
  }

  tcp::socket socket_;
  net::steady_timer timer_;
  const SessionContext& context_;
  const ServeConfig& config_;
  std::shared_ptr<ConnectionSlots> slots_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  std::optional<bhttp::response<bhttp::empty_body>> continue_;
  std::optional<bhttp::response<bhttp::string_body>> response_;
  Phase phase_ = Phase::idle;
  std::atomic<std::chrono::steady_clock::rep> idle_since_{-1};  ///< idle_since() as ticks, -1: not idle
  std::uint64_t timer_generation_ = 0;
  std::uint64_t request_number_ = 0;  ///< tells a stale watch_for_close from the current one
  /// Set when the client of the job in the worker pool has gone; shared with the job.
  std::shared_ptr<std::atomic<bool>> abandoned_;
  bool timed_out_ = false;
  bool stopping_ = false;
  bool keep_alive_ = false;
  Clock::time_point start_ = Clock::now();
  std::string method_;
  std::string target_;
  std::string_view endpoint_ = "unmatched";
  unsigned status_ = 0;
};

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
      context_{service, pool, config, stopping_},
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
