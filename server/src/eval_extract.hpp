// Feature extraction for the CLI's search and eval (issue 4): many files (and,
// for the paper protocol, variants of them) through analyze(), `jobs` at a
// time, with an optional cache keyed by file content so that a second
// evaluation with other weights does not extract again.
#pragma once

#include "topomatch/analyze.hpp"
#include "topomatch/error.hpp"
#include "topomatch/similarity.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch::cli {

/// The seven variants of the paper's section 5 protocol, plus the model itself.
enum class Variant { original, rotate_xy, rotate_yz, scale_xy, scale_yz, keep75, keep50, keep25 };
inline constexpr Variant all_variants[] = {Variant::original, Variant::rotate_xy, Variant::rotate_yz,
                                           Variant::scale_xy, Variant::scale_yz,  Variant::keep75,
                                           Variant::keep50,   Variant::keep25};

/// "original", "rotate_xy", ... as used in cache keys and outputs.
std::string_view to_string(Variant variant) noexcept;
/// `base` with the variant's transform or decimation set (docs/evaluation.md lists them).
AnalyzeOptions variant_options(AnalyzeOptions base, Variant variant);

struct ExtractJob {
  std::filesystem::path file;
  Variant variant = Variant::original;
};

struct Features {
  Descriptor topo;
  Signature signature;
  D2Descriptor d2;
  double extract_ms = 0.0;  ///< wall time of the extraction; 0 when it came from the cache
  bool cached = false;
};

struct ExtractOptions {
  AnalyzeOptions analyze;
  unsigned jobs = 2;                             ///< files extracted at the same time
  std::optional<std::filesystem::path> cache_dir;  ///< none: no cache
  std::string progress_label;                    ///< empty: no progress bar
};

/// Extracts every job; the results are in job order. A refused file is an
/// Error in its slot, the others go on.
std::vector<Expected<Features>> extract_all(std::span<const ExtractJob> jobs, const ExtractOptions& options);

/// "FILE: code: message", the one-line refusal every command prints.
std::string refusal_line(const std::filesystem::path& file, const Error& error);

}  // namespace topomatch::cli
