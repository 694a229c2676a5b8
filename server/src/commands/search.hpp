// `topomatch search QUERY FILES...` ranks mesh files by their similarity to a
// query mesh; `topomatch search QUERY --db DB` ranks a database's models.
#pragma once

#include "topomatch/match/model_similarity.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace topomatch::cli {

struct SearchArgs {
  std::filesystem::path query;
  std::vector<std::filesystem::path> targets;  ///< files and folders (not recursed); or:
  std::filesystem::path db;                    ///< a database, opened read-only
  std::size_t k = 10;                          ///< results; 0 = all
  MatchOptions match;
  std::string method = "spectral";             ///< a method name (method.hpp); "topo" is the paper's
  bool json = false;
  unsigned jobs = 2;                           ///< files extracted at the same time
  ReadOptions read;                            ///< limits and cleaning for every mesh read
  bool exact = false;                          ///< db: rank every model, not the prefilter's candidates
  bool no_expansion = false;                   ///< spectral: RankOptions::expand off
  bool no_shape = false;                       ///< spectral: RankOptions::shape off
  bool no_diffusion = false;                   ///< spectral, --db: rank by the query alone (SearchOptions::diffuse off)
  std::size_t candidates = 0;                  ///< db: prefilter candidates; 0 = the default
};

/// Prints the ranking (a table, or JSON). Exactly one of targets and db must
/// be given. Over files the query itself (same file, or same bytes) is left
/// out, and unreadable files are reported and skipped. Returns 0, or 1 after
/// a refusal line (unreadable query or database, bad arguments).
int run_search(const SearchArgs& args);

}  // namespace topomatch::cli
