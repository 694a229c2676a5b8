// `topomatch serve`: the HTTP/JSON retrieval service (issue 6). Wires the
// store, the ranking snapshot, the api Service, the worker pool and the Beast
// listener; exits 0 after SIGINT/SIGTERM once requests in flight are answered.
#include "commands.hpp"
#include "http_server.hpp"
#include "serve_config.hpp"
#include "worker_pool.hpp"

#include "topomatch/api/service.hpp"
#include "topomatch/storage/snapshot.hpp"
#include "topomatch/storage/store.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace topomatch::cli {

namespace {

struct ServeArgs {
  std::string db;
  std::string admin_token_file;
  ServeConfig config;
  std::uint64_t max_vertices = ReadOptions{}.max_vertices;
  std::uint64_t max_faces = ReadOptions{}.max_faces;
  unsigned extract_threads = 1;
  std::int64_t read_timeout_ms = 30'000;
  std::int64_t idle_timeout_ms = 60'000;
  std::int64_t write_timeout_ms = 30'000;
  std::int64_t shutdown_timeout_ms = 30'000;
};

/// The token in `path`, surrounding whitespace removed. Errors: io_error, bad_parameter (empty file).
Expected<std::string> token_from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::io_error, "cannot read admin token file " + path);
  std::stringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  auto first = token.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return make_error(ErrorCode::bad_parameter, "admin token file " + path + " is empty");
  token = token.substr(first, token.find_last_not_of(" \t\r\n") - first + 1);
  return token;
}

int serve(ServeArgs args) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("topomatch"));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  ServeConfig& config = args.config;
  config.read_timeout = std::chrono::milliseconds(args.read_timeout_ms);
  config.idle_timeout = std::chrono::milliseconds(args.idle_timeout_ms);
  config.write_timeout = std::chrono::milliseconds(args.write_timeout_ms);
  config.shutdown_timeout = std::chrono::milliseconds(args.shutdown_timeout_ms);
  if (config.workers == 0) config.workers = std::max(1u, std::thread::hardware_concurrency());

  api::ServiceOptions options;
  options.max_body_bytes = config.max_body_bytes;
  options.analyze.read.max_vertices = args.max_vertices;
  options.analyze.read.max_faces = args.max_faces;
  options.analyze.descriptor.threads = args.extract_threads;
  if (!args.admin_token_file.empty()) {
    auto token = token_from_file(args.admin_token_file);
    if (!token) {
      spdlog::error("{}", token.error().message);
      return 1;
    }
    options.admin_token = std::move(*token);
  }

  auto store = storage::Store::open(args.db);
  if (!store) {
    spdlog::error("cannot open {}: {}", args.db, store.error().message);
    return 1;
  }
  auto snapshot = storage::Snapshot::load(*store);
  if (!snapshot) {
    spdlog::error("cannot load the index of {}: {}", args.db, snapshot.error().message);
    return 1;
  }
  // Queries and uploads are described as the stored models were (after
  // `reindex --bands 30`, a default query would match nothing).
  auto collection = store->collection_options();
  if (!collection) {
    spdlog::error("cannot read the descriptor options of {}: {}", args.db, collection.error().message);
    return 1;
  }
  if (*collection) {
    options.analyze.descriptor = (*collection)->options;
    options.analyze.descriptor.threads = args.extract_threads;
    if ((*collection)->others > 0) {
      spdlog::warn("{} models have descriptors of other options than the {} queries are described like (run reindex)",
                   (*collection)->others, (*collection)->models);
    }
    if ((*collection)->outdated > 0) {
      spdlog::warn("{} models have descriptors of an older format than version {} (run reindex)",
                   (*collection)->outdated, Descriptor::current_format_version);
    }
  }
  auto data = snapshot->data();
  for (auto id : data->corrupt) spdlog::warn("model {} left out of the index: its stored descriptor is corrupt", id);

  api::Service service(*store, *snapshot, options);
  WorkerPool pool(config.workers, config.queue_capacity);
  boost::asio::io_context io(static_cast<int>(config.io_threads));
  HttpServer server(io, service, pool, config);
  auto endpoint = server.listen();
  if (!endpoint) {
    spdlog::error("{}", endpoint.error().message);
    return 1;
  }
  if (!options.admin_token) {
    spdlog::warn("admin endpoints are disabled (no --admin-token-file): POST/DELETE /api/v1/admin/... answer 403");
  }
  spdlog::info("listening on http://{}:{} ({} models from {}, {} io threads, {} workers, queue {})",
               endpoint->address().to_string(), endpoint->port(), data->size(), args.db, config.io_threads,
               config.workers, config.queue_capacity);
  data.reset();

  // Shutdown: stop accepting and close idle connections; run() returns when
  // the last request in flight is answered, or the watchdog ends it.
  std::mutex done_mutex;
  std::condition_variable done_cv;
  bool done = false;
  std::thread watchdog;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    spdlog::info("signal {}: finishing requests in flight, then exiting", signal);
    server.stop();
    watchdog = std::thread([&] {
      std::unique_lock lock(done_mutex);
      if (!done_cv.wait_for(lock, config.shutdown_timeout, [&] { return done; })) {
        spdlog::warn("shutdown timeout: {} connections still open, exiting anyway", server.open_sessions());
        io.stop();
      }
    });
  });

  std::vector<std::thread> io_threads;
  for (unsigned i = 1; i < config.io_threads; ++i) io_threads.emplace_back([&] { io.run(); });
  io.run();
  for (auto& thread : io_threads) thread.join();
  {
    std::lock_guard lock(done_mutex);
    done = true;
  }
  done_cv.notify_all();
  if (watchdog.joinable()) watchdog.join();
  pool.stop();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve", "Serve the HTTP/JSON retrieval API (docs/api.md)");
  cmd->add_option("--db", args->db, "SQLite model index")->envname("TOPOMATCH_DB")->required();
  cmd->add_option("--host", args->config.host, "IP address to listen on")->envname("TOPOMATCH_HOST")
      ->capture_default_str();
  cmd->add_option("--port", args->config.port, "TCP port; 0 picks a free one (logged at start)")
      ->envname("TOPOMATCH_PORT")->capture_default_str();
  cmd->add_option("--threads", args->config.workers, "worker threads for extraction and ranking (0 = all cores)")
      ->envname("TOPOMATCH_THREADS")->capture_default_str();
  cmd->add_option("--io-threads", args->config.io_threads, "threads for sockets and cheap endpoints")
      ->envname("TOPOMATCH_IO_THREADS")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--queue", args->config.queue_capacity, "heavy requests that may wait for a worker; more get 503")
      ->envname("TOPOMATCH_QUEUE")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--admin-token-file", args->admin_token_file, "file holding the admin bearer token")
      ->envname("TOPOMATCH_ADMIN_TOKEN_FILE");
  cmd->add_option("--max-body-bytes", args->config.max_body_bytes, "largest request body")
      ->envname("TOPOMATCH_MAX_BODY_BYTES")->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))
      ->capture_default_str();
  cmd->add_option("--max-vertices", args->max_vertices, "largest uploaded mesh, vertices")
      ->envname("TOPOMATCH_MAX_VERTICES")->capture_default_str();
  cmd->add_option("--max-faces", args->max_faces, "largest uploaded mesh, faces")
      ->envname("TOPOMATCH_MAX_FACES")->capture_default_str();
  cmd->add_option("--extract-threads", args->extract_threads, "threads inside one extraction (0 = one below 20k vertices, else up to 8)")
      ->envname("TOPOMATCH_EXTRACT_THREADS")->capture_default_str();
  cmd->add_option("--max-header-bytes", args->config.max_header_bytes, "request line plus headers")
      ->envname("TOPOMATCH_MAX_HEADER_BYTES")->capture_default_str();
  cmd->add_option("--max-header-count", args->config.max_header_count, "header fields per request")
      ->envname("TOPOMATCH_MAX_HEADER_COUNT")->capture_default_str();
  cmd->add_option("--read-timeout-ms", args->read_timeout_ms, "time to receive a whole request; then 408")
      ->envname("TOPOMATCH_READ_TIMEOUT_MS")->check(CLI::Range(1, 3'600'000))->capture_default_str();
  cmd->add_option("--idle-timeout-ms", args->idle_timeout_ms, "keep-alive wait for the next request")
      ->envname("TOPOMATCH_IDLE_TIMEOUT_MS")->check(CLI::Range(1, 3'600'000))->capture_default_str();
  cmd->add_option("--write-timeout-ms", args->write_timeout_ms, "time to send one response")
      ->envname("TOPOMATCH_WRITE_TIMEOUT_MS")->check(CLI::Range(1, 3'600'000))->capture_default_str();
  cmd->add_option("--shutdown-timeout-ms", args->shutdown_timeout_ms, "after SIGINT/SIGTERM, wait for requests in flight")
      ->envname("TOPOMATCH_SHUTDOWN_TIMEOUT_MS")->check(CLI::Range(1, 3'600'000))->capture_default_str();
  cmd->callback([args] { exit_code() = serve(*args); });
}

}  // namespace topomatch::cli
