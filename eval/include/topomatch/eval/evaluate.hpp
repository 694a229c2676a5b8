// Retrieval quality of the methods over a labelled collection: every model a
// query against all the others, itself left out (paper section 5 and the
// usual shape-benchmark measures, retrieval_metrics.hpp).
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/eval/features.hpp"
#include "topomatch/eval/retrieval_metrics.hpp"
#include "topomatch/eval/variants.hpp"
#include "topomatch/model/method.hpp"
#include "topomatch/match/diffusion.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace topomatch::eval {

/// One model of the evaluated collection.
struct LabeledModel {
  std::size_t source = 0;  ///< row of the labels file it came from
  Variant variant = Variant::original;
  std::string label;
  const Features* features = nullptr;
};

/// The constants a method's scores are calibrated with, as measured on this
/// collection (docs/evaluation.md, "Calibration"): the spectral method's
/// median term distances over every pair of different models and the tau
/// that puts the mean score of two models of one class (originals, not
/// variants) at 0.95; ShapeDNA's median distance.
struct Calibration {
  /// Per term ("spectrum", "shapedna", "hks", "points", "shape"), or "distance".
  std::map<std::string, double> medians;
  double tau = 0.0;                       ///< spectral only, for the weights ranked with
  std::size_t pairs = 0;
};

/// The spectral method's terms, in the order of SpectralTermWeights.
inline constexpr std::array<const char*, 5> spectral_term_names{"spectrum", "shapedna", "hks", "points", "shape"};
/// How much each term counts in the fused distance D = sum w_k d_k / c_k /
/// sum w_k: the product ranks by the three global terms alone; an ablation
/// turns some off or ranks by the points too.
using SpectralTermWeights = std::array<double, 5>;
inline constexpr SpectralTermWeights product_weights{1.0, 1.0, 1.0, 0.0, 0.0};

/// How the spectral method ranks in an evaluation.
struct SpectralRanking {
  SpectralCalibration constants;          ///< the product's unless told otherwise
  SpectralTermWeights weights = product_weights;
  /// Measure the constants on the collection evaluated and rank with those
  /// ("choose on this set"); `constants` are then ignored.
  bool calibrate = false;
  /// Query expansion (RankOptions::expand), as the product ranks.
  bool expand = true;
  /// The gated shape term (RankOptions::shape), as the product ranks.
  bool shape = true;
  /// Ranking by the collection (diffusion.hpp), as the product ranks.
  bool diffuse = true;
  DiffusionOptions diffusion;
  /// The upload protocol: each query is taken out of the collection and of
  /// its graph before it is ranked, as an uploaded mesh is not in them; by
  /// default every model is a query with the others stored (SHREC's
  /// protocol). Only the diffused ranking tells the two apart.
  bool upload_queries = false;
};

/// The measures of one method over one collection.
struct MethodResult {
  std::string method;                                ///< to_string(Method)
  RetrievalMetrics overall;                          ///< mean over every query
  std::map<std::string, RetrievalMetrics> per_class; ///< mean over the queries of each class
  /// Paper protocol: mean over the queries that are each variant ("original", "keep25", ...).
  std::map<std::string, RetrievalMetrics> per_variant;
  /// Paper protocol: the mean similarity of each model to its own variant, by
  /// variant: how invariant the method is to that change.
  std::map<std::string, double> self_similarity;
  double within_class_similarity = 0.0;   ///< mean similarity of two different models of one class
  double between_class_similarity = 0.0;  ///< mean similarity of two models of different classes
  double pair_us = 0.0;                   ///< mean wall time of one comparison, microseconds
  std::optional<Calibration> calibration;  ///< spectral and ShapeDNA: measured on this collection
  /// Spectral: the constants and weights it ranked with, and whether it
  /// expanded the queries.
  std::optional<SpectralCalibration> ranked_with;
  SpectralTermWeights weights = product_weights;
  bool expand = true;
  bool shape = true;
  bool diffuse = true;
  bool upload_queries = false;
};

/// `method` over `models` (each must carry the method's descriptor,
/// asserted): each model with a class of two or more is a query; queries
/// alone in their class are skipped. `match` is the paper method's W_t, W_s;
/// `spectral` how the spectral method ranks.
MethodResult evaluate(Method method, std::span<const LabeledModel> models, const MatchOptions& match,
                      const SpectralRanking& spectral = {});

/// What to evaluate: a labels file over a data folder, methods and protocol.
struct EvalSettings {
  std::filesystem::path dir;          ///< the labels' `file` paths are relative to it
  std::filesystem::path labels;       ///< CSV: file,<class column>,...
  std::string class_column = "class";
  std::vector<Method> methods{all_methods.begin(), all_methods.end()};
  bool paper_protocol = false;        ///< each file plus its variants
  std::vector<Variant> variants;      ///< paper protocol: the variants used; empty = all seven
  MatchOptions match;
  SpectralRanking spectral;
  FeatureOptions features;            ///< extraction options (part of the cache key), jobs, cache
};

/// A model that could not be used, and why.
struct SkippedModel {
  ExtractJob job;
  Error error;
};

struct EvalRun {
  std::size_t files = 0;                       ///< rows of the labels file
  std::vector<Features> features;              ///< owned by the run; `models` point into it
  std::vector<LabeledModel> models;            ///< the collection evaluated (refused ones left out)
  std::vector<SkippedModel> skipped;
  std::size_t cached = 0;                      ///< models whose features came from the cache
  double extract_seconds = 0.0;                ///< wall time of the extraction step
  std::vector<MethodResult> results;           ///< one per method, in the settings' order; none when fewer than two models are usable
};

/// Reads the labels, extracts every model (and variant) with the
/// descriptors the methods need, evaluates each method. `progress(done,
/// total)` is called as extraction proceeds. Errors: bad_parameter (no
/// method), those of labeled_files, parse_error when the labels name no file.
Expected<EvalRun> run_evaluation(const EvalSettings& settings,
                                 const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace topomatch::eval
