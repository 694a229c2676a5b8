#include "serve.hpp"

#include "app/web_assets.hpp"
#include "http/http_server.hpp"
#include "topomatch/base/worker_pool.hpp"
#include "topomatch/base/read_file.hpp"
#include "topomatch/index/index.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace topomatch::cli {
namespace {

/// The token in `path`, surrounding whitespace removed. Errors: io_error, bad_parameter (empty file).
Expected<std::string> token_from_file(const std::filesystem::path& path) {
  auto text = read_file(path, 64 * 1024);
  if (!text) return make_error(text.error().code, "cannot read admin token file " + path.string() + ": " + text.error().message);
  std::string token = std::move(*text);
  auto first = token.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
    return make_error(ErrorCode::bad_parameter, "admin token file " + path.string() + " is empty");
  token = token.substr(first, token.find_last_not_of(" \t\r\n") - first + 1);
  return token;
}


/// A thread that applies other processes' changes to `index` every `period`
/// (Index::follow) until stopped; none for a period of 0. Errors are logged
/// at most once a minute.
std::jthread follow_database(index::Index& index, std::chrono::milliseconds period) {
  if (period.count() <= 0) return {};
  return std::jthread([&index, period](std::stop_token stop) {
    std::mutex m;
    std::condition_variable_any cv;
    auto last_warning = std::chrono::steady_clock::time_point{};
    std::size_t reloads = index.reloads();
    while (!stop.stop_requested()) {
      {
        std::unique_lock lock(m);
        cv.wait_for(lock, stop, period, [] { return false; });
      }
      if (stop.stop_requested()) break;
      auto applied = index.follow();
      if (!applied) {
        if (std::chrono::steady_clock::now() - last_warning > std::chrono::minutes(1)) {
          spdlog::warn("following the database: {}", applied.error().message);
          last_warning = std::chrono::steady_clock::now();
        }
      } else if (*applied > 0) {
        if (index.reloads() != reloads)
          spdlog::warn("following the database: this server fell further behind than the change log reaches; "
                       "reloaded all {} models",
                       index.size());
        reloads = index.reloads();
        spdlog::info("followed {} changes made by other processes ({} models)", *applied, index.size());
      }
    }
  });
}

/// The start-up lines about what opening the index did.
void log_opening(const index::Index& index, const std::filesystem::path& db, double seconds) {
  if (const auto* prefilter = index.prefilter()) {
    const auto& r = index.prefilter_report();
    if (r.built)
      spdlog::info("prefilter: built for {} models in {:.1f} s ({})", prefilter->size(), r.seconds, r.why_built);
    else
      spdlog::info("prefilter: loaded {} models in {:.1f} s (reconciled: {} added, {} removed, {} replaced)",
                   prefilter->size(), r.seconds, r.added, r.removed, r.replaced);
  }
  if (!index.graph_report().empty()) spdlog::info("{}", index.graph_report());
  spdlog::info("opened {} in {:.1f} s (snapshot {:.1f} s)", db.string(), seconds, index.snapshot_seconds());
}

/// The defaults that depend on the machine (workers, connection limit), the
/// page's assets and the admin token; false (logged) when the token file
/// cannot be read.
bool settle(ServeArgs& args) {
  if (args.config.workers == 0) args.config.workers = std::max(1u, std::thread::hardware_concurrency());
  if (args.config.max_connections == 0) {
    rlimit limit{};
    const bool known = ::getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY;
    args.config.max_connections = http::default_max_connections(known ? limit.rlim_cur : 1u << 20);
  }
  api::ServiceOptions& options = args.service;
  options.assets = web_assets();
  if (!args.admin_token_file.empty()) {
    auto token = token_from_file(args.admin_token_file);
    if (!token) {
      spdlog::error("{}", token.error().message);
      return false;
    }
    options.admin_token = std::move(*token);
  }
  return true;
}

/// Runs the server until SIGINT or SIGTERM: then it stops accepting, closes
/// idle connections, and returns when the last request in flight is
/// answered or the shutdown timeout ends it.
void run_until_signalled(boost::asio::io_context& io, http::HttpServer& server, const http::ServeConfig& config) {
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
}

}  // namespace

int run_serve(ServeArgs args) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("topomatch"));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");
  const http::ServeConfig& config = args.config;
  if (!settle(args)) return 1;
  api::ServiceOptions& options = args.service;

  std::error_code exists_error;
  const bool existed = std::filesystem::exists(args.db, exists_error);
  if (!existed && !args.create) {
    spdlog::error("no database at {}: check --db, or pass --create (TOPOMATCH_CREATE=1) to start a new one",
                  args.db.string());
    return 1;
  }
  if (!existed) spdlog::info("creating a new database at {} (--create)", args.db.string());
  const auto opening = std::chrono::steady_clock::now();
  index::IndexOptions index_options;
  index_options.prefilter = args.prefilter;
  index_options.diffusion = DiffusionOptions{};
  auto index = index::Index::open(args.db, index_options);
  if (!index) {
    spdlog::error("cannot open {}: {}", args.db.string(), index.error().message);
    return 1;
  }
  log_opening(*index, args.db, std::chrono::duration<double>(std::chrono::steady_clock::now() - opening).count());
  // Queries and uploads are described as the stored models were (after
  // `reindex --bands 30`, a default query would match nothing).
  if (index->collection()) options.analyze.descriptor = index->collection()->options;
  for (const std::string& warning : index->warnings()) spdlog::warn("{}", warning);

  // Follow the database: another process (topomatch ingest/remove, a second
  // server) may change it; a takedown reaches this server within --follow-ms.
  std::jthread follower = follow_database(*index, args.follow);

  api::Service service(*index, options);
  WorkerPool pool(config.workers, config.queue_capacity, config.fast_workers);
  boost::asio::io_context io(static_cast<int>(config.io_threads));
  http::HttpServer server(io, service, pool, config);
  auto endpoint = server.listen();
  if (!endpoint) {
    spdlog::error("{}", endpoint.error().message);
    return 1;
  }
  if (!options.admin_token) {
    spdlog::warn("admin endpoints are disabled (no --admin-token-file): POST/DELETE /api/v1/admin/... answer 403");
  }
  spdlog::info("listening on http://{}:{} ({} models from {}, {} io threads, {} workers and {} for searches by id, "
               "queue {}, at most {} connections)",
               endpoint->address().to_string(), endpoint->port(), index->size(), args.db.string(), config.io_threads,
               config.workers, config.fast_workers, config.queue_capacity, server.max_connections());

  run_until_signalled(io, server, config);
  pool.stop();
  follower = {};  // joined before the index it follows is saved and closed
  if (auto saved = index->save_prefilter(); !saved) spdlog::warn("{}", saved.error().message);
  spdlog::info("stopped");
  return 0;
}

}  // namespace topomatch::cli
