// What every command that reads a mesh shares: the refusal line, the read
// limits as options, and "read or refuse" helpers. The rule (issue 2): a file
// that cannot be used gives exit code 1 and exactly one line on stderr,
//   topomatch: cat.off: parse_error: line 12: expected 3 coordinates
#pragma once

#include "topomatch/descriptor.hpp"
#include "topomatch/error.hpp"
#include "topomatch/mesh_report.hpp"
#include "topomatch/read_options.hpp"
#include "topomatch/similarity.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <utility>

namespace topomatch::cli {

/// Prints "topomatch: INPUT: CODE: MESSAGE" as one line on stderr (newlines in
/// the message become spaces), sets exit_code() to 1 and returns 1.
int refuse(const std::filesystem::path& input, const Error& error);

/// The value of `result`, or nullopt after refuse(input, error).
template <class T>
std::optional<T> value_or_refuse(const std::filesystem::path& input, Expected<T>&& result) {
  if (!result) {
    refuse(input, result.error());
    return std::nullopt;
  }
  return std::move(*result);
}

/// check_mesh_file, or nullopt after printing the refusal.
std::optional<MeshReport> check_mesh_or_refuse(const std::filesystem::path& path, const ReadOptions& options = {});

/// Adds --max-bytes, --max-vertices, --max-faces and --single-component to
/// `command`, bound to `options` (defaults shown in --help are ReadOptions').
void add_read_options(CLI::App& command, ReadOptions& options);

/// Adds the extraction thresholds --plain-lsd, --bands, --min-branch-length
/// and --min-branch-area to `command`, bound to `options` (defaults shown in
/// --help are DescriptorOptions'; --plain-lsd clears depth_first_check).
void add_descriptor_options(CLI::App& command, DescriptorOptions& options);

/// --wt and --ws (W_t, W_s of section 4, each in [0, 1]) into `options`; the
/// same names as the HTTP API's wt and ws parameters.
void add_match_options(CLI::App& command, MatchOptions& options);

}  // namespace topomatch::cli
