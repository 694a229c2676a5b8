#include "topomatch/base/write_file.hpp"

#include <atomic>
#include <fstream>
#include <string>
#include <unistd.h>

namespace topomatch {

Expected<void> write_file(const std::filesystem::path& path, std::string_view bytes) {
  // Unique per process and call: concurrent writers of one path never share a temporary.
  static std::atomic<unsigned long> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) return make_error(ErrorCode::io_error, path.string() + ": cannot open for writing");
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.close();
      if (!out) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        return make_error(ErrorCode::io_error, path.string() + ": write failed");
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
      std::filesystem::remove(tmp, ec);
      return make_error(ErrorCode::io_error, path.string() + ": cannot replace: " + ec.message());
    }
    return {};
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return make_error(ErrorCode::io_error, path.string() + ": " + e.what());
  }
}

}  // namespace topomatch
