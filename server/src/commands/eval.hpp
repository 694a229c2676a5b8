// `topomatch eval`: retrieval quality of the methods on a labelled collection
// (the paper's section 5 protocol with --protocol paper). The work is the eval
// library's; this is its command line face.
#pragma once

#include "topomatch/eval/evaluate.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace topomatch::cli {

struct EvalArgs {
  eval::EvalSettings settings;
  std::vector<std::string> variants;  ///< names as given; validated here
  std::filesystem::path out = "eval-out";
  std::string cache;                  ///< empty: the default cache folder
  bool no_cache = false;
  std::string title;                  ///< empty: the labels file's name
  std::vector<std::string> spectral_terms;  ///< empty: the product's three
  std::filesystem::path calibration;  ///< a metrics.json whose spectral constants to rank with
};

/// Writes metrics.json, metrics.csv and pr.svg into `out` and prints the
/// overall table; 0, or 1 after a refusal line.
int run_eval(EvalArgs args);

}  // namespace topomatch::cli
