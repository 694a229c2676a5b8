// A minimal blocking HTTP/1.1 client on POSIX sockets for the loopback tests
// and benchmarks of `topomatch serve`: it depends on nothing the server uses,
// and on no test framework (benchmarks include it too).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace topomatch::testing {

struct HttpReply {
  int status = 0;                            ///< 0: no valid response (connection closed or garbage)
  std::map<std::string, std::string> headers;  ///< names lower-cased
  std::string body;
};

/// A connected TCP socket to 127.0.0.1:port, closed on destruction. Throws
/// std::system_error when it cannot connect (a failed test, an aborted benchmark).
class Connection {
public:
  /// `receive_timeout`: a hung server fails the caller instead of hanging it.
  explicit Connection(int port, std::chrono::seconds receive_timeout = std::chrono::seconds(30)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "socket");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      int error = errno;
      ::close(fd_);
      throw std::system_error(error, std::generic_category(), "connect to 127.0.0.1:" + std::to_string(port));
    }
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval timeout{static_cast<decltype(timeval::tv_sec)>(receive_timeout.count()), 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~Connection() {
    if (fd_ >= 0) ::close(fd_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Sends all of `bytes`; false when the peer has closed.
  bool send_all(std::string_view bytes) {
    while (!bytes.empty()) {
      auto n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  }

  /// Reads one response (Content-Length framed; with `to_head`, the answer
  /// to a HEAD request, which has no body whatever its Content-Length says);
  /// status 0 when the server closed before a complete response.
  HttpReply read_reply(bool to_head = false) {
    HttpReply reply;
    std::size_t header_end;
    while ((header_end = buffer_.find("\r\n\r\n")) == std::string::npos) {
      if (!fill()) return reply;
    }
    std::string head = buffer_.substr(0, header_end);
    buffer_.erase(0, header_end + 4);
    auto line_end = head.find("\r\n");
    std::string status_line = head.substr(0, line_end);
    if (status_line.size() < 12 || !status_line.starts_with("HTTP/1.")) return reply;
    std::size_t pos = line_end == std::string::npos ? head.size() : line_end + 2;
    while (pos < head.size()) {
      auto end = head.find("\r\n", pos);
      if (end == std::string::npos) end = head.size();
      std::string line = head.substr(pos, end - pos);
      pos = end + 2;
      auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string name = line.substr(0, colon);
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      auto value_start = line.find_first_not_of(' ', colon + 1);
      reply.headers[name] = value_start == std::string::npos ? "" : line.substr(value_start);
    }
    std::size_t length =
        !to_head && reply.headers.count("content-length") ? std::stoul(reply.headers["content-length"]) : 0;
    while (buffer_.size() < length) {
      if (!fill()) return reply;
    }
    reply.body = buffer_.substr(0, length);
    buffer_.erase(0, length);
    reply.status = std::stoi(status_line.substr(9, 3));
    return reply;
  }

  /// True when the server has closed the connection (reads EOF or an error).
  bool closed_by_peer() { return !fill(); }

  /// True when something (bytes or the peer's close) is ready to read within
  /// `timeout`, or already buffered.
  bool readable_within(std::chrono::milliseconds timeout) {
    if (!buffer_.empty()) return true;
    pollfd entry{fd_, POLLIN, 0};
    return ::poll(&entry, 1, static_cast<int>(timeout.count())) > 0;
  }

private:
  bool fill() {
    char chunk[65536];
    auto n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) return false;
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  std::string buffer_;
};

/// The bytes of one HTTP/1.1 request with Content-Length.
inline std::string http_request_bytes(const std::string& method, const std::string& target, const std::string& body = {},
                                      const std::vector<std::pair<std::string, std::string>>& headers = {},
                                      bool keep_alive = false) {
  std::string out = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (const auto& [name, value] : headers) out += name + ": " + value + "\r\n";
  if (!body.empty() || method == "POST") out += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  if (!keep_alive) out += "Connection: close\r\n";
  return out + "\r\n" + body;
}

/// One request on a fresh connection.
inline HttpReply http_call(int port, const std::string& method, const std::string& target, const std::string& body = {},
                           const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  Connection connection(port);
  if (!connection.send_all(http_request_bytes(method, target, body, headers))) return {};
  return connection.read_reply();
}

}  // namespace topomatch::testing
