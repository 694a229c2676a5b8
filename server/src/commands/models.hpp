// `topomatch models`: list what a model database holds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace topomatch::cli {

struct ModelsArgs {
  std::filesystem::path db;
  std::optional<std::string> label;
  std::uint64_t offset = 0;
  std::int64_t after = 0;  ///< only ids above this one
  std::uint64_t limit = 0;  ///< 0: every model
  bool json = false;
};

/// 0 with the list on stdout (a table and a count on stderr, or JSON); 1
/// after a refusal line.
int run_models(const ModelsArgs& args);

}  // namespace topomatch::cli
