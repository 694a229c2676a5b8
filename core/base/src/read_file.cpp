#include "topomatch/base/read_file.hpp"

#include <fstream>
#include <iterator>

namespace topomatch {

Expected<std::string> read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  try {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return make_error(ErrorCode::io_error, "no such file");
    if (std::filesystem::is_directory(status)) return make_error(ErrorCode::io_error, "is a directory, not a file");
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes)
      return make_error(ErrorCode::input_too_large,
                        std::to_string(size) + " bytes, over the limit of " + std::to_string(max_bytes));
    std::ifstream file(path, std::ios::binary);
    if (!file) return make_error(ErrorCode::io_error, "cannot open for reading");
    std::string bytes;
    if (!ec) {
      // A regular file: read exactly its size.
      bytes.resize(static_cast<std::size_t>(size));
      file.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (file.gcount() != static_cast<std::streamsize>(bytes.size()))
        return make_error(ErrorCode::io_error, "read failed");
      return bytes;
    }
    // No size (a pipe, a device): read to the end, still under the limit.
    char buffer[1 << 16];
    while (file.read(buffer, sizeof buffer) || file.gcount() > 0) {
      bytes.append(buffer, static_cast<std::size_t>(file.gcount()));
      if (bytes.size() > max_bytes)
        return make_error(ErrorCode::input_too_large, "over the limit of " + std::to_string(max_bytes) + " bytes");
    }
    if (file.bad()) return make_error(ErrorCode::io_error, "read failed");
    return bytes;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::io_error, std::string("reading failed: ") + e.what());
  }
}

}  // namespace topomatch
