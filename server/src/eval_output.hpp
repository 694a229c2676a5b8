// What `topomatch eval` writes: metrics.json, metrics.csv and pr.svg.
#pragma once

#include "topomatch/retrieval_metrics.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace topomatch::cli {

/// The measures of one method over one collection.
struct MethodResult {
  std::string method;                                ///< "topo", "d2"
  RetrievalMetrics overall;                          ///< mean over every query
  std::map<std::string, RetrievalMetrics> per_class; ///< mean over the queries of each class
  /// Paper protocol: mean over the queries that are each variant ("original", "keep25", ...).
  std::map<std::string, RetrievalMetrics> per_variant;
  /// Paper protocol: the mean similarity of each model to its own variant, by
  /// variant: how invariant the method is to that change.
  std::map<std::string, double> self_similarity;
  double within_class_similarity = 0.0;   ///< mean similarity of two different models of one class
  double between_class_similarity = 0.0;  ///< mean similarity of two models of different classes
  double pair_us = 0.0;                              ///< mean wall time of one comparison, microseconds
};

/// metrics.csv: `method,class,nn,ft,st,e,dcg,map,p_at_r1`, one row per method
/// with class `all`, then one per method and class.
std::string metrics_csv(const std::vector<MethodResult>& results);

/// pr.svg: the interpolated precision-recall curve of each method on one plot
/// with axes, ticks, a grid, a legend and `title` on top.
std::string pr_svg(const std::vector<MethodResult>& results, const std::string& title);

}  // namespace topomatch::cli
