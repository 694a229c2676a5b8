#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace topomatch::testing {

std::optional<fs::path> shared_data_dir() {
  fs::path dir = TOPOMATCH_SHARED_DATA;
  if (const char* env = std::getenv("TOPOMATCH_SHARED_DATA"); env && *env) dir = env;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return fs::canonical(dir, ec);
  return std::nullopt;
}

std::optional<fs::path> shared_data_or_skip(std::string_view what) {
  auto dir = shared_data_dir();
  if (!dir) {
    WARN("SKIPPED: " << what << " needs ../shared/data (or $TOPOMATCH_SHARED_DATA), which is absent");
  }
  return dir;
}

fs::path topomatch_binary() { return TOPOMATCH_BINARY; }

fs::path source_dir() { return TOPOMATCH_SOURCE_DIR; }

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = fs::temp_directory_path() /
                     ("topomatch-test-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter++) + "-" + std::to_string(rd() % 100000));
    std::error_code ec;
    if (fs::create_directory(candidate, ec)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void write_file(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("write failed: " + path.string());
}

}  // namespace topomatch::testing
