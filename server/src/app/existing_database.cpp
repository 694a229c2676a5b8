#include "existing_database.hpp"

namespace topomatch::cli {
namespace {

Expected<void> database_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return make_error(ErrorCode::io_error, "no such database file");
  return {};
}

storage::StoreOptions existing(bool read_only) {
  storage::StoreOptions options;
  options.read_only = read_only;
  options.create = false;
  return options;
}

}  // namespace

Expected<storage::Store> existing_store(const std::filesystem::path& path, bool read_only) {
  if (auto ok = database_file(path); !ok) return std::unexpected(ok.error());
  return storage::Store::open(path, existing(read_only));
}

Expected<index::Index> existing_index(const std::filesystem::path& path, bool read_only, bool prefilter,
                                      bool diffusion) {
  if (auto ok = database_file(path); !ok) return std::unexpected(ok.error());
  index::IndexOptions options;
  if (prefilter) options.prefilter = index::PrefilterOptions{};
  if (diffusion) options.diffusion = DiffusionOptions{};
  options.store = existing(read_only);
  options.readers = 0;  // a command runs its reads one at a time: the writer connection serves them
  return index::Index::open(path, options);
}

}  // namespace topomatch::cli
