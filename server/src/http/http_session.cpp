#include "http_session.hpp"

#include "topomatch/api/auth.hpp"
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

void Session::run() {
  net::dispatch(socket_.get_executor(), [self = shared_from_this()] { self->wait_for_request(); });
}

void Session::on_stop() {
  stopping_ = true;
  if (phase_ == Phase::idle) close();
}

void Session::evict_if_idle(std::chrono::milliseconds min_idle) {
  if (phase_ != Phase::idle) return;
  const auto since = idle_since();
  if (!since || std::chrono::steady_clock::now() - *since < min_idle) return;
  if (buffer_.size() > 0 || readable_state() == Readable::bytes) return;
  context_.service.metrics().record_idle_eviction();
  close();
}

std::optional<std::chrono::steady_clock::time_point> Session::idle_since() const {
  const auto ticks = idle_since_.load(std::memory_order_relaxed);
  if (ticks < 0) return std::nullopt;
  return std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(ticks));
}

void Session::arm(std::chrono::milliseconds after) {
  ++timer_generation_;
  timer_.expires_after(after);
  timer_.async_wait([self = shared_from_this(), generation = timer_generation_](beast::error_code ec) {
    if (ec || generation != self->timer_generation_) return;
    self->on_timeout();
  });
}

void Session::disarm() {
  ++timer_generation_;
  timer_.cancel();
}

void Session::on_timeout() {
  if (phase_ == Phase::reading) {
    // Cancelling (not closing) lets the read handler still send its 408.
    timed_out_ = true;
    beast::error_code ignored;
    socket_.cancel(ignored);
  } else if (phase_ == Phase::idle || phase_ == Phase::writing) {
    close();
  } else if (phase_ == Phase::closed) {
    // A lingering close's time is up.
    beast::error_code ignored;
    socket_.close(ignored);
  }
}

void Session::wait_for_request() {
  if (stopping_ || context_.stopping) return close();
  if (buffer_.size() > 0) return begin_read();  // a pipelined request is already here
  phase_ = Phase::idle;
  idle_since_.store(std::chrono::steady_clock::now().time_since_epoch().count(), std::memory_order_relaxed);
  arm(config_.idle_timeout);
  await_request();
}

void Session::await_request() {
  socket_.async_wait(tcp::socket::wait_read, [self = shared_from_this()](beast::error_code ec) {
    if (ec || self->phase_ != Phase::idle) return self->close();
    switch (self->readable_state()) {
      case Readable::bytes: return self->begin_read();
      case Readable::closed: return self->close();
      case Readable::nothing: return self->await_request();
    }
  });
}

Session::Readable Session::readable_state() {
  char byte = 0;
  const auto n = ::recv(socket_.native_handle(), &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  if (n > 0) return Readable::bytes;
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return Readable::nothing;
  return Readable::closed;
}

void Session::begin_read() {
  ++request_number_;
  phase_ = Phase::reading;
  idle_since_.store(-1, std::memory_order_relaxed);
  timed_out_ = false;
  start_ = Clock::now();
  arm(config_.read_timeout);
  read_head();
}

void Session::refuse_head(std::string_view bytes, const Error& error) {
  // Named in the log line and counted per route like any other refusal.
  const std::string_view line = bytes.substr(0, bytes.find_first_of("\r\n"));
  const auto space = line.find(' ');
  method_ = std::string(line.substr(0, std::min<std::size_t>(space, 32)));
  if (space != std::string_view::npos) {
    const std::string_view rest = line.substr(space + 1);
    target_ = std::string(rest.substr(0, std::min<std::size_t>(rest.find(' '), 2048)));
  }
  kind_ = api::classify(method_, target_);
  disarm();
  send(api::error_response(error), true);
}

void Session::read_head() {
  const std::string_view bytes(static_cast<const char*>(buffer_.data().data()), buffer_.size());
  if (const auto end = bytes.find("\r\n\r\n"); end != std::string_view::npos) {
    if (auto error = api::framing_error(bytes.substr(0, end + 2))) return refuse_head(bytes, *error);
    return parse_head();
  }
  // A head whose lines end in LF alone never brings the CRLF CRLF waited for:
  // refused as soon as its first bare LF arrives, not at the read timeout.
  if (auto error = api::bare_lf_error(bytes)) return refuse_head(bytes, *error);
  if (bytes.size() > config_.max_header_bytes) return parse_head();
  const std::size_t room = std::max<std::size_t>(1024, config_.max_header_bytes + 4 - bytes.size());
  socket_.async_read_some(buffer_.prepare(std::min<std::size_t>(room, 16 * 1024)),
                          [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                            if (ec) return self->fail_read(ec);
                            self->buffer_.commit(n);
                            self->read_head();
                          });
}

void Session::parse_head() {
  parser_.emplace();
  parser_->header_limit(config_.max_header_bytes);
  parser_->body_limit(context_.service.options().max_body_bytes);
  bhttp::async_read_header(socket_, buffer_, *parser_,
                          [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
}

std::optional<Error> Session::read_error(beast::error_code ec) const {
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
  if (ec == bhttp::error::buffer_overflow) {
    return Error{ErrorCode::headers_too_large,
                 "a chunk extension or the trailer fields are over the limit of " +
                     std::to_string(config_.max_header_bytes) + " bytes"};
  }
  if (ec == bhttp::error::header_limit) {
    return Error{ErrorCode::headers_too_large,
                 "request headers are over the limit of " + std::to_string(config_.max_header_bytes) + " bytes"};
  }
  return Error{ErrorCode::bad_parameter, "malformed HTTP request: " + ec.message()};
}

void Session::fail_read(beast::error_code ec) {
  disarm();
  if (auto error = read_error(ec)) return send(api::error_response(*error), true);
  close();
}

void Session::on_header(beast::error_code ec) {
  if (ec) return fail_read(ec);
  const auto& header = parser_->get();
  method_ = std::string(header.method_string());
  target_ = std::string(header.target());
  kind_ = api::classify(method_, target_);  // so refusals below are counted per route
  auto field_count = static_cast<std::size_t>(std::distance(header.begin(), header.end()));
  if (field_count > config_.max_header_count) {
    disarm();
    return send(api::error_response(Error{ErrorCode::headers_too_large,
                                          "more than " + std::to_string(config_.max_header_count) +
                                              " header fields"}),
                true);
  }
  // An admin request without the right token is answered before its body is
  // read or continued: reading 64 MiB from anyone only to refuse it would make
  // the body limit a memory budget for anonymous clients. A small body already
  // sent is read first, as before: closing with it unread would reset the
  // connection under the answer.
  const bool expects_continue = beast::iequals(header[bhttp::field::expect], "100-continue");
  const auto length = parser_->content_length();
  const bool large = parser_->chunked() || (length && *length > early_refusal_bytes);
  if (kind_.admin && (expects_continue || large)) {
    std::optional<std::string_view> authorization;
    if (const auto it = header.find(bhttp::field::authorization); it != header.end())
      authorization = std::string_view(it->value().data(), it->value().size());
    if (auto ok = api::admin_authorized(authorization, context_.service.options().admin_token); !ok) {
      disarm();
      return send(api::error_response(ok.error()), true);
    }
  }
  if (length && *length > 0 && !hold_body(static_cast<std::size_t>(*length))) return;
  if (expects_continue) {
    continue_.emplace(bhttp::status::continue_, header.version());
    return bhttp::async_write(socket_, *continue_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->read_body();
    });
  }
  read_body();
}

void Session::read_body() {
  if (parser_->chunked()) return read_chunks();
  bhttp::async_read(socket_, buffer_, *parser_,
                   [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_body(ec); });
}

namespace {

/// Whether bytes the parser left unread while it waits for a chunk-size line
/// or the trailer end a line with an LF that has no CR before it. A '\n'
/// first in them may follow a consumed '\r', so it is not counted.
bool bare_lf_in_pending(std::string_view pending) {
  return api::bare_lf_error(pending.starts_with('\n') ? pending.substr(1) : pending).has_value();
}

}  // namespace

void Session::read_chunks() {
  // The parser is fed by hand: Beast's own read keeps reading while the
  // parser waits for a CRLF, which a bare LF line never brings. The parser
  // takes chunk data as soon as it arrives, so what it leaves unread is
  // always part of a chunk-size or trailer line.
  for (;;) {
    if (parser_->is_done()) return on_body({});
    if (buffer_.size() == 0) break;
    beast::error_code ec;
    const std::size_t used = parser_->put(buffer_.data(), ec);
    buffer_.consume(used);
    if (ec == bhttp::error::need_more) break;
    if (ec) return fail_read(ec);
    if (used == 0) break;
  }
  if (!hold_body(parser_->get().body().size() + buffer_.size())) return;
  const auto pending = buffer_.data();
  if (bare_lf_in_pending(std::string_view(static_cast<const char*>(pending.data()), pending.size()))) {
    disarm();
    return send(api::error_response(Error{ErrorCode::bad_parameter,
                                          "malformed HTTP request: a chunk-size or trailer line ends with an LF "
                                          "without CR"}),
                true);
  }
  const std::size_t room = buffer_.max_size() - buffer_.size();
  if (room == 0) return fail_read(bhttp::error::buffer_overflow);
  socket_.async_read_some(buffer_.prepare(std::min<std::size_t>(room, 16 * 1024)),
                          [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                            if (ec == net::error::eof && n == 0) return self->fail_read(bhttp::error::partial_message);
                            if (ec) return self->fail_read(ec);
                            self->buffer_.commit(n);
                            self->read_chunks();
                          });
}

void Session::on_body(beast::error_code ec) {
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

  phase_ = Phase::running;
  if (!kind_.heavy) return send(context_.service.handle_request(request), false);

  abandoned_ = std::make_shared<std::atomic<bool>>(false);
  request.cancelled = abandoned_;  // a query's extraction stops once its client has gone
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
  if (!context_.pool.try_submit(std::move(job), kind_.extracts ? WorkerPool::Lane::slow : WorkerPool::Lane::fast)) {
    context_.service.metrics().record_rejected();
    return send(api::error_response(Error{ErrorCode::busy, "the extraction queue is full; retry later"}), true);
  }
  watch_for_close();
}

void Session::watch_for_close() {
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

void Session::abandon() {
  abandoned_->store(true);
  const double ms = ms_since(start_);
  spdlog::info("{} {} client closed the connection before the answer; dropped after {:.1f}ms", method_, path(), ms);
  context_.service.metrics().record_dropped(kind_.endpoint);
  close();
}

std::string_view Session::path() const {
  auto path = std::string_view(target_).substr(0, target_.find('?'));
  return path.empty() ? "-" : path;
}

void Session::send(api::Response answer, bool close_after) {
  if (phase_ == Phase::closed) return;
  // Refused while its request was still arriving: the rest may follow.
  linger_ = close_after && phase_ == Phase::reading;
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

bool Session::hold_body(std::size_t n) {
  if (n <= body_held_) return true;
  if (context_.bodies.take(n - body_held_)) {
    body_held_ = n;
    return true;
  }
  disarm();
  send(api::error_response(Error{ErrorCode::busy, "request bodies in flight are at the server's budget of " +
                                                      std::to_string(context_.bodies.limit()) +
                                                      " bytes (--max-body-memory); retry later"}),
       true);
  return false;
}

void Session::release_body() noexcept {
  context_.bodies.give(body_held_);
  body_held_ = 0;
}

void Session::on_write(beast::error_code ec, std::size_t bytes) {
  disarm();
  release_body();
  const double seconds = ms_since(start_) / 1000.0;
  const std::string_view method = method_.empty() ? "-" : std::string_view(method_);
  if (ec) {
    // The client reset the connection or stopped reading (write timeout): its choice, not a server error.
    spdlog::info("{} {} {} answer not delivered: {} ({:.1f}ms)", method, path(), status_, ec.message(),
                 seconds * 1000.0);
    context_.service.metrics().record_dropped(kind_.endpoint);
  } else {
    // A 5xx is the server's failure, which an operator must see among the info lines.
    const auto level = status_ >= 500 ? spdlog::level::err : spdlog::level::info;
    spdlog::log(level, "{} {} {} {} {:.1f}ms", method, path(), status_, bytes, seconds * 1000.0);
    context_.service.metrics().record_request(kind_.endpoint, status_, seconds);
  }
  response_.reset();
  method_.clear();
  target_.clear();
  kind_ = {};
  if (ec || !keep_alive_) return close();
  wait_for_request();
}

void Session::close() {
  if (phase_ == Phase::closed) return;
  phase_ = Phase::closed;
  idle_since_.store(-1, std::memory_order_relaxed);
  disarm();
  beast::error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_send, ignored);
  if (!linger_) {
    socket_.close(ignored);
    return;
  }
  // A client still sending (a body refused by its head) would have the
  // kernel reset the connection at close, and a reset can discard the
  // answer before the client reads it: what it sends is read and dropped
  // until it stops, 1 MiB or 2 s, then the socket closes.
  arm(std::chrono::seconds(2));
  linger(0);
}

void Session::linger(std::size_t dropped) {
  buffer_.consume(buffer_.size());
  socket_.async_read_some(buffer_.prepare(read_room), [self = shared_from_this(), dropped](beast::error_code ec, std::size_t n) {
    self->buffer_.commit(n);
    if (ec || dropped + n > (std::size_t{1} << 20)) {
      self->disarm();
      beast::error_code ignored;
      self->socket_.close(ignored);
      return;
    }
    self->linger(dropped + n);
  });
}

}  // namespace topomatch::http
