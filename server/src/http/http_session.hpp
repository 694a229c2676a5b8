// One connection of `topomatch serve`, as in Beast's advanced_server example:
// it reads a request, hands it to the api layer (on the worker pool when
// heavy) and writes the answer, with every wait bounded by a timer. It owns
// its read/write cycle; the listener (http_server.hpp) only starts it, asks
// the idle ones to make room and stops it.
#pragma once

#include "http_server.hpp"

#include "topomatch/api/http_message.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/base/ms_since.hpp"

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace topomatch::http {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = net::ip::tcp;

class Session : public std::enable_shared_from_this<Session> {
public:
  /// `slots` has counted this connection already; the session releases it when destroyed.
  Session(tcp::socket socket, const SessionContext& context, std::shared_ptr<ConnectionSlots> slots)
      : socket_(std::move(socket)), timer_(socket_.get_executor()), context_(context), config_(context.config),
        slots_(std::move(slots)) {
    // What the parser has not consumed yet is bounded: a head, or one chunk
    // header or the trailer fields, at most max_header_bytes, plus one read.
    // Beast waits for a whole chunk-extension line or trailer before parsing
    // it, and would otherwise buffer hundreds of megabytes of either.
    buffer_.max_size(config_.max_header_bytes + read_room);
  }
  /// The most one read adds to the buffer.
  static constexpr std::size_t read_room = 64 * 1024;
  /// An unauthorised admin request whose body is larger than this (or of
  /// unknown length, or awaiting 100 Continue) is refused before its body.
  static constexpr std::uint64_t early_refusal_bytes = 1 << 20;
  ~Session() {
    // A job that outlived its connection held the body until now.
    release_body();
    // The socket closes first, so that the descriptor is free when the listener resumes.
    beast::error_code ignored;
    socket_.close(ignored);
    slots_->release();
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void run();

  /// Called on the session's strand when the server stops.
  void on_stop();

  /// Called on the session's strand: closes the connection if it has waited
  /// for a request for at least `min_idle` and none has begun to arrive (the
  /// listener needs its slot). A request whose bytes are here is read.
  void evict_if_idle(std::chrono::milliseconds min_idle);

  /// Since when (steady clock) this connection waits for a request, or
  /// nullopt while it reads, runs or writes one. Any thread.
  std::optional<std::chrono::steady_clock::time_point> idle_since() const;

  net::any_io_executor executor() { return socket_.get_executor(); }

private:
  enum class Phase { idle, reading, running, writing, closed };

  // Every timer expiry carries the generation it was armed for, so an expiry
  // that raced with a re-arm is ignored.
  void arm(std::chrono::milliseconds after);

  void disarm();

  void on_timeout();

  void wait_for_request();

  // The idle timer stays armed across a stale readiness event, so a client
  // still gets the whole idle timeout and no more.
  void await_request();

  enum class Readable { bytes, closed, nothing };

  /// What the socket holds after a read-readiness event: bytes, the client's
  /// close (FIN or reset), or nothing at all. The last is common: Asio's
  /// reactor completes whichever waits are queued by the time it processes
  /// an event from epoll, not when epoll reported it, so the event for a
  /// body's last segment, whose bytes a read has consumed meanwhile, can
  /// complete a wait registered after that read. Peeking tells the three apart
  /// without taking a byte; ::recv rather than socket_.receive because
  /// Asio's synchronous receive waits when there is nothing to read.
  Readable readable_state();

  void begin_read();

  // Beast unfolds obsolete line folding and acts on some transfer codings
  // it cannot decode (gzip alone: no body at all, so the body is read as the
  // next request), so the raw head is checked before Beast parses it:
  // the buffer is filled until it holds the whole head, or more than the
  // header limit, which Beast then refuses with 431.
  /// Answers a head refused before parsing (api::framing_error) and closes.
  void refuse_head(std::string_view bytes, const Error& error);
  void read_head();

  void parse_head();

  /// The answer to a read that failed, or nullopt when the connection just ends quietly.
  std::optional<Error> read_error(beast::error_code ec) const;

  void fail_read(beast::error_code ec);

  void on_header(beast::error_code ec);

  void read_body();
  /// A chunked body, read a piece at a time so that a bare LF ending a
  /// chunk-size or trailer line is refused as soon as it arrives.
  void read_chunks();
  /// close()'s reading and dropping of what the client still sends.
  void linger(std::size_t dropped);
  bool linger_ = false;  ///< close() lingers: the answer refused a request still arriving
  /// Holds `n` bytes of the body budget in all for this request (more as a
  /// chunked body grows); false past the budget, and the 503 is sent.
  bool hold_body(std::size_t n);
  void release_body() noexcept;
  std::size_t body_held_ = 0;

  void on_body(beast::error_code ec);

  // While its job is queued or running, the connection should carry nothing:
  // the client's FIN (or a reset) means it has gone. A readiness event alone
  // proves nothing (see readable_state), so a stale one only re-arms the
  // watch. A client that pipelines its next request is still there, and is
  // not watched further. A client that half-closes (shutdown of its sending
  // side) and still waits for the answer is taken for gone too: HTTP/1.1
  // clients do not do that.
  void watch_for_close();

  /// The client left before its answer: skip the job if it has not started,
  /// drop its answer if it has, and close. The worker cannot be interrupted
  /// mid-extraction (core has no cancellation point), so a running job ends first.
  void abandon();

  std::string_view path() const;

  void send(api::Response answer, bool close_after);

  void on_write(beast::error_code ec, std::size_t bytes);

  void close();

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
  /// The request's route, as classified from method_ and target_ (its
  /// endpoint names it in the metrics; "unmatched" between requests).
  api::RequestClass kind_;
  unsigned status_ = 0;
};

}  // namespace topomatch::http
