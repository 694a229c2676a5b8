// Loopback helpers for the `topomatch serve` tests: the built binary run as a
// child process on a free port; the HTTP client is tests/support/http_client.hpp.
#pragma once

#include "generated_meshes.hpp"
#include "http_client.hpp"
#include "test_support.hpp"

#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace topomatch::testing {

/// `topomatch serve --db DB --port 0 ARGS...` as a child process; the port is
/// read from its start-up log line. SIGTERM and reaped on destruction.
class ServerProcess {
public:
  ServerProcess(const std::filesystem::path& db, const std::filesystem::path& log,
                std::vector<std::string> extra_args = {})
      : log_(log) {
    std::vector<std::string> args = {topomatch_binary().string(), "serve", "--db", db.string(), "--create", "--port", "0"};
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
  return mesh_bytes(generated_shape(kind, limbs, 0, pose, vertices), MeshFormat::off);
}

/// The number of times `needle` occurs in `text`.
inline std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++count;
  return count;
}

}  // namespace topomatch::testing
