// Loopback helpers for the `topomatch serve` tests: the built binary run as a
// child process on a free port, and a minimal blocking HTTP/1.1 client on
// POSIX sockets (so that the tests depend on nothing the server uses).
#pragma once

#include "test_support.hpp"

#include "topomatch/shapes.hpp"
#include "topomatch/write_mesh.hpp"

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace topomatch::testing {

struct HttpReply {
  int status = 0;                            ///< 0: no valid response (connection closed or garbage)
  std::map<std::string, std::string> headers;  ///< names lower-cased
  std::string body;
};

/// A connected TCP socket to 127.0.0.1:port, closed on destruction.
class Connection {
public:
  explicit Connection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd_ >= 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval timeout{30, 0};  // a hung server fails the test instead of hanging it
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

  /// Reads one response (Content-Length framed); status 0 when the server
  /// closed before a complete response.
  HttpReply read_reply() {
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
    std::size_t length = reply.headers.count("content-length") ? std::stoul(reply.headers["content-length"]) : 0;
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

/// `topomatch serve --db DB --port 0 ARGS...` as a child process; the port is
/// read from its start-up log line. SIGTERM and reaped on destruction.
class ServerProcess {
public:
  ServerProcess(const std::filesystem::path& db, const std::filesystem::path& log,
                std::vector<std::string> extra_args = {})
      : log_(log) {
    std::vector<std::string> args = {topomatch_binary().string(), "serve", "--db", db.string(), "--port", "0"};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      std::string text = log_text();
      auto at = text.find("listening on http://127.0.0.1:");
      if (at != std::string::npos) {
        auto digits = text.substr(at + std::strlen("listening on http://127.0.0.1:"));
        port_ = std::stoi(digits);
        return;
      }
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL("topomatch serve exited at start:\n" << text);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    FAIL("topomatch serve did not log its port:\n" << log_text());
  }

  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string log_text() const {
    try {
      return read_file(log_);
    } catch (...) {
      return {};
    }
  }

  /// Sends `signal` and waits for the exit; the exit code, or -1 when it did not exit normally.
  int stop(int signal = SIGTERM) {
    REQUIRE(pid_ > 0);
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
};

/// A generated creature (or plain shape) as OFF bytes.
inline std::string generated_off(ShapeKind kind, int pose, std::size_t vertices, int limbs = 4) {
  ShapeOptions options;
  options.kind = kind;
  options.pose = pose;
  options.limbs = limbs;
  options.target_vertices = vertices;
  auto shape = generate_shape(options);
  REQUIRE(shape);
  return mesh_bytes(shape->mesh, MeshFormat::off);
}

/// The number of times `needle` occurs in `text`.
inline std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++count;
  return count;
}

}  // namespace topomatch::testing
