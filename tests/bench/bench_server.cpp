// Service speed: searches per second and p50/p99 latency of the real
// `topomatch serve` over loopback, 1,000 models stored, from 8 concurrent
// keep-alive clients: a query by stored id (matching only) and an uploaded
// 5k-vertex mesh (extraction plus matching).
//
// The 1,000 stored models are 25 generated creatures (2,000 vertices, 5 limb
// counts x 5 poses), each analysed once and stored 40 times under distinct
// bytes (an OFF comment), so that setup takes seconds instead of 1,000
// extractions; ranking cost depends on the point sets, which are real.
#include "http_client.hpp"
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/shapes/generate_shape.hpp"
#include "topomatch/storage/store.hpp"
#include "topomatch/mesh/write_mesh.hpp"

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace topomatch;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// Not test_support's file helpers: they pull in Catch2's main (http_client.hpp does not).
std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct ScratchDir {
  fs::path path = fs::temp_directory_path() / ("topomatch-bench-server-" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
constexpr int stored_models = 1000;
constexpr int clients = 8;

std::string generated(int limbs, int pose, std::size_t vertices) {
  ShapeOptions options;
  options.limbs = limbs;
  options.pose = pose;
  options.target_vertices = vertices;
  auto shape = generate_shape(options);
  if (!shape) throw std::runtime_error("generate_shape: " + shape.error().message);
  return mesh_bytes(shape->mesh, MeshFormat::off);
}

/// The database, the server process and the query mesh, made once.
class Bench {
public:
  Bench() {
    auto db = dir_.path / "bench.db";
    {
      auto store = storage::Store::open(db);
      if (!store) throw std::runtime_error(store.error().message);
      std::vector<std::pair<std::string, Analysis>> bases;
      for (int limbs = 2; limbs <= 6; ++limbs) {
        for (int pose = 0; pose < 5; ++pose) {
          std::string bytes = generated(limbs, pose, 2000);
          auto analysis = analyze(std::as_bytes(std::span(bytes.data(), bytes.size())), MeshFormat::off);
          if (!analysis) throw std::runtime_error("analyze: " + analysis.error().message);
          bases.emplace_back(std::move(bytes), std::move(*analysis));
        }
      }
      for (int i = 0; i < stored_models; ++i) {
        const auto& [bytes, analysis] = bases[static_cast<std::size_t>(i) % bases.size()];
        auto model = storage::new_model("m" + std::to_string(i), bytes + "# copy " + std::to_string(i) + "\n",
                                        analysis, "k" + std::to_string(2 + (i % bases.size()) / 5));
        if (auto put = store->put(model); !put) throw std::runtime_error(put.error().message);
      }
    }
    upload_ = generated(4, 7, 5000);
    start_server(db);
  }

  ~Bench() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  int port() const { return port_; }
  const std::string& upload() const { return upload_; }

private:
  void start_server(const std::filesystem::path& db) {
    auto log = dir_.path / "serve.log";
    pid_ = ::fork();
    if (pid_ == 0) {
      int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      std::string binary = TOPOMATCH_BINARY;
      std::string db_arg = db.string();
      ::execl(binary.c_str(), binary.c_str(), "serve", "--db", db_arg.c_str(), "--create", "--port", "0", "--queue", "256",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    for (int attempt = 0; attempt < 3000; ++attempt) {
      std::string text = file_text(log);
      if (auto at = text.find("listening on http://127.0.0.1:"); at != std::string::npos) {
        port_ = std::stoi(text.substr(at + std::strlen("listening on http://127.0.0.1:")));
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("topomatch serve did not start");
  }

  ScratchDir dir_;
  std::string upload_;
  pid_t pid_ = -1;
  int port_ = 0;
};

Bench& bench() {
  static Bench instance;
  return instance;
}

/// `per_client` requests from each of `clients` threads; sets manual time and
/// the searches_per_s, p50_ms and p99_ms counters.
template <class MakeRequest>
void run_burst(benchmark::State& state, int per_client, MakeRequest make_request) {
  const int port = bench().port();
  for (auto _ : state) {
    std::vector<std::vector<double>> latencies(clients);
    std::vector<int> errors(clients, 0);
    auto start = Clock::now();
    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&, c] {
        // Uploads queue behind each other on 2 cores: wait far longer than the tests do.
        testing::Connection client(port, std::chrono::seconds(600));
        std::mt19937 rng(static_cast<unsigned>(c + 1));
        for (int i = 0; i < per_client; ++i) {
          std::string request = make_request(rng);
          auto t0 = Clock::now();
          if (!client.send_all(request) || client.read_reply().status != 200) ++errors[c];
          latencies[c].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
      });
    }
    for (auto& t : threads) t.join();
    double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(seconds);
    std::vector<double> all;
    for (auto& l : latencies) all.insert(all.end(), l.begin(), l.end());
    std::sort(all.begin(), all.end());
    auto quantile = [&](double q) { return all[std::min(all.size() - 1, static_cast<std::size_t>(q * all.size()))]; };
    int error_count = 0;
    for (int e : errors) error_count += e;
    state.counters["searches_per_s"] = static_cast<double>(all.size()) / seconds;
    state.counters["p50_ms"] = quantile(0.50);
    state.counters["p99_ms"] = quantile(0.99);
    state.counters["errors"] = error_count;
  }
}

void BM_serve_search_by_id(benchmark::State& state) {
  bench();
  run_burst(state, 100, [](std::mt19937& rng) {
    return "GET /api/v1/models/" + std::to_string(1 + rng() % stored_models) +
           "/similar?k=10 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  });
}
BENCHMARK(BM_serve_search_by_id)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_serve_search_by_upload_5k(benchmark::State& state) {
  const std::string request = "POST /api/v1/search?k=10 HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: model/x-off\r\n"
                              "Content-Length: " + std::to_string(bench().upload().size()) + "\r\n\r\n" + bench().upload();
  run_burst(state, 4, [&](std::mt19937&) { return request; });
}
BENCHMARK(BM_serve_search_by_upload_5k)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
