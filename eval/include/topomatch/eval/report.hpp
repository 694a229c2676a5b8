// What an evaluation writes: metrics.json, metrics.csv and pr.svg.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/eval/evaluate.hpp"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace topomatch::eval {

/// {"nn", "ft", "st", "e", "dcg", "map", "p_at_r1", "pr": [{"recall", "precision"} x 21]}
nlohmann::json retrieval_metrics_json(const RetrievalMetrics& metrics);

/// metrics.json: the dataset, the options, extraction counts and, per
/// method, the measures overall, per class and (paper protocol) per variant,
/// with the self, within-class and between-class similarities.
nlohmann::json metrics_json(const EvalSettings& settings, const EvalRun& run);

/// metrics.csv: `method,class,nn,ft,st,e,dcg,map,p_at_r1`, one row per method
/// with class `all`, then one per method and class.
std::string metrics_csv(const std::vector<MethodResult>& results);

/// pr.svg: the interpolated precision-recall curve of each method on one plot
/// with axes, ticks, a grid, a legend and `title` on top.
std::string pr_svg(const std::vector<MethodResult>& results, const std::string& title);

/// Writes the three files into `out` (created when missing). Errors: io_error.
Expected<void> write_report(const std::filesystem::path& out, const EvalSettings& settings, const EvalRun& run,
                            const std::string& title);

/// How many of the run's models were described by the wrap of their parts,
/// and how many were refined first (docs/mesh-input.md).
struct SurfaceCounts {
  std::size_t wrapped = 0;
  std::size_t refined = 0;
};
SurfaceCounts surface_counts(const EvalRun& run);

}  // namespace topomatch::eval
