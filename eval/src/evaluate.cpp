#include "topomatch/eval/evaluate.hpp"

#include "topomatch/base/ms_since.hpp"
#include "topomatch/base/run_on_threads.hpp"
#include "topomatch/eval/labels.hpp"
#include "topomatch/match/rank.hpp"
#include "topomatch/match/shapedna_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <memory>
#include <optional>
#include <thread>

namespace topomatch::eval {

namespace {

/// The four raw term distances of the spectral method (the points' only
/// when asked: they cost a bipartite matching), of the canonical copies and,
/// where both models have one, of the affine copies (the points the same).
struct SpectralTerms {
  std::array<double, 5> canonical{};
  std::optional<std::array<double, 5>> affine;
};
SpectralTerms spectral_terms(const SpectralSignature& a, const SpectralSignature& b, bool points) {
  const SpectralScores s = spectral_scores(a, b);
  const double p = points ? spectral_points_match(a, b).distance : 0.0;
  const double shape = shape_distance(a.shape, b.shape);
  SpectralTerms out;
  out.canonical = {s.terms[0], s.terms[1], s.terms[2], p, shape};
  if (a.has_affine() && b.has_affine()) out.affine = {s.affine_terms[0], s.affine_terms[1], s.affine_terms[2], p, shape};
  return out;
}

double constant_of(const SpectralCalibration& c, std::size_t term) {
  switch (term) {
    case 0: return c.spectrum;
    case 1: return c.shapedna;
    case 2: return c.hks;
    case 3: return c.points;
    default: return c.shape;
  }
}

/// D = sum w_k d_k / c_k / sum w_k.
double fused_distance(const std::array<double, 5>& terms, const SpectralCalibration& c, const SpectralTermWeights& w) {
  double d = 0.0, total = 0.0;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    if (w[k] == 0.0) continue;
    d += w[k] * terms[k] / constant_of(c, k);
    total += w[k];
  }
  return total > 0.0 ? d / total : 0.0;
}

/// The smaller of the two copies' D (the canonical one alone where a model
/// has no affine copy), as the product ranks.
double fused_distance(const SpectralTerms& t, const SpectralCalibration& c, const SpectralTermWeights& w) {
  const double canonical = fused_distance(t.canonical, c, w);
  return t.affine ? std::min(canonical, fused_distance(*t.affine, c, w)) : canonical;
}

/// Every hit of `models[q]` against all models, best first, by the method.
std::vector<RankedHit> ranked_all(Method method, std::size_t q, const RankOptions& options, const SpectralTermWeights& w,
                                  const std::vector<Signature>& signatures, const std::vector<SpectralSignature>& spectral,
                                  const std::vector<ShapeDnaDescriptor>& shapedna, const std::vector<D2Descriptor>& d2) {
  switch (method) {
    case Method::paper: return rank(signatures[q], signatures, options);
    case Method::spectral: {
      if (w == product_weights) return rank_spectral(spectral[q], spectral, options);
      RankOptions ablation = options;
      ablation.spectral_metric = [&](const SpectralSignature& a, const SpectralSignature& b) {
        return fused_distance(spectral_terms(a, b, w[3] != 0.0), options.spectral, w);
      };
      return rank_spectral(spectral[q], spectral, ablation);
    }
    case Method::shapedna: return rank_shapedna(shapedna[q], shapedna, options);
    case Method::d2: return rank_d2(d2[q], d2, options);
  }
  return {};
}

/// The diffusion graph of the collection: every model a node, itself left
/// out of its own lists.
DiffusionGraph collection_graph(const std::vector<SpectralSignature>& spectral, const RankOptions& options,
                                const DiffusionOptions& diffusion) {
  DiffusionGraph graph(diffusion);
  const SpectralCollection collection(spectral);
  std::vector<Neighbourhood> nodes(spectral.size());
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  RankOptions one_thread = options;  // the lists are ranked side by side already
  one_thread.threads = 1;
  run_on_threads(threads, [&](unsigned t) {
    for (std::size_t i = t; i < spectral.size(); i += threads) {
      const std::size_t self[] = {i};
      nodes[i] = spectral_neighbourhood(spectral[i], collection, diffusion.neighbours, one_thread, self);
    }
  });
  graph.begin_batch();
  for (std::size_t i = 0; i < nodes.size(); ++i) graph.set(static_cast<std::uint32_t>(i), std::move(nodes[i]));
  graph.end_batch();
  return graph;
}

/// Model q's ranking by the collection (rank_spectral_diffused) against all
/// the others. With `upload` the query is first taken out of the graph (the
/// nodes that named it get lists without it) and put back after.
std::vector<RankedHit> diffused_ranking(std::size_t q, const std::vector<SpectralSignature>& spectral,
                                        DiffusionGraph& graph, const RankOptions& options, bool upload) {
  const SpectralCollection collection(spectral);
  const auto node = static_cast<std::uint32_t>(q);
  std::vector<std::pair<std::uint32_t, Neighbourhood>> saved;
  if (upload) {
    for (const std::uint32_t i : std::vector<std::uint32_t>(graph.pointing_to(node))) {
      saved.emplace_back(i, graph.neighbourhood(i));
      const std::size_t out[] = {i, q};
      graph.set(i, spectral_neighbourhood(spectral[i], collection, graph.options().neighbours, options, out));
    }
    saved.emplace_back(node, graph.neighbourhood(node));
    graph.clear(node);
  }
  const SpectralGraphView view{&graph, [](std::size_t i) { return static_cast<std::uint32_t>(i); },
                               [&](std::uint32_t slot) { return slot < spectral.size() ? &spectral[slot] : nullptr; }};
  const std::size_t self[] = {q};
  auto hits = rank_spectral_diffused(spectral[q], collection, view, options, self, node);
  if (upload)
    for (auto it = saved.rbegin(); it != saved.rend(); ++it) graph.set(it->first, std::move(it->second));
  return hits;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

/// The spectral constants of this collection for weights `w`
/// (evaluate.hpp, Calibration); the constants as a SpectralCalibration in
/// `constants` (unmatched as the product's).
Calibration spectral_calibration(std::span<const LabeledModel> models, const std::vector<SpectralSignature>& s,
                                 const SpectralTermWeights& w, SpectralCalibration& constants) {
  std::array<std::vector<double>, 5> terms;
  std::vector<SpectralTerms> same_class;
  for (std::size_t i = 0; i < models.size(); ++i) {
    for (std::size_t j = i + 1; j < models.size(); ++j) {
      if (models[i].source == models[j].source) continue;  // a model and its own variant
      const auto t = spectral_terms(s[i], s[j], true);
      for (std::size_t k = 0; k < t.canonical.size(); ++k) terms[k].push_back(t.canonical[k]);
      if (models[i].label == models[j].label && models[i].variant == Variant::original &&
          models[j].variant == Variant::original)
        same_class.push_back(t);
    }
  }
  Calibration c;
  c.pairs = terms[0].size();
  constants = SpectralCalibration{};
  double* slot[5] = {&constants.spectrum, &constants.shapedna, &constants.hks, &constants.points, &constants.shape};
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const double m = median(std::move(terms[k]));
    c.medians[spectral_term_names[k]] = m;
    if (m > 0.0) *slot[k] = m;
  }
  // tau with mean exp(-D / tau) = 0.95 over the same-class pairs: the mean
  // rises with tau, so bisect on it.
  std::vector<double> distance;
  for (const auto& t : same_class) distance.push_back(fused_distance(t, constants, w));
  if (!distance.empty()) {
    double lo = 1e-3, hi = 1e3;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const double tau = std::sqrt(lo * hi);
      double mean = 0.0;
      for (const double d : distance) mean += std::exp(-d / tau);
      mean /= static_cast<double>(distance.size());
      (mean < 0.95 ? lo : hi) = tau;
    }
    c.tau = std::sqrt(lo * hi);
    constants.tau = c.tau;
  }
  return c;
}

Calibration shapedna_calibration(std::span<const LabeledModel> models, const std::vector<ShapeDnaDescriptor>& s) {
  std::vector<double> distances;
  for (std::size_t i = 0; i < models.size(); ++i)
    for (std::size_t j = i + 1; j < models.size(); ++j)
      if (models[i].source != models[j].source) distances.push_back(shapedna_distance(s[i].eigenvalues, s[j].eigenvalues));
  Calibration c;
  c.pairs = distances.size();
  c.medians = {{"distance", median(std::move(distances))}};
  return c;
}

}  // namespace

MethodResult evaluate(Method method, std::span<const LabeledModel> models, const MatchOptions& match,
                      const SpectralRanking& ranking) {
  std::vector<Signature> signatures;
  std::vector<SpectralSignature> spectral;
  std::vector<ShapeDnaDescriptor> shapedna;
  std::vector<D2Descriptor> d2;
  for (const LabeledModel& m : models) {
    switch (method) {
      case Method::paper: signatures.push_back(m.features->signature); break;
      case Method::spectral:
        assert(m.features->spectral_signature);
        spectral.push_back(*m.features->spectral_signature);
        break;
      case Method::shapedna:
        assert(m.features->shapedna);
        shapedna.push_back(*m.features->shapedna);
        break;
      case Method::d2:
        assert(m.features->d2);
        d2.push_back(*m.features->d2);
        break;
    }
  }
  std::map<std::string, std::size_t> class_size;
  for (const LabeledModel& m : models) ++class_size[m.label];

  MethodResult result;
  result.method = std::string(to_string(method));
  std::vector<RetrievalMetrics> all;
  std::map<std::string, std::vector<RetrievalMetrics>> by_class, by_variant;
  std::map<std::string, std::pair<double, std::size_t>> self;
  std::pair<double, std::size_t> within{0.0, 0}, between{0.0, 0};
  RankOptions rank_options;
  rank_options.match = match;
  rank_options.spectral = ranking.constants;
  rank_options.k = 0;
  rank_options.expand = ranking.expand;
  rank_options.shape.enabled = ranking.shape;
  if (method == Method::spectral) {
    SpectralCalibration measured;
    result.calibration = spectral_calibration(models, spectral, ranking.weights, measured);
    if (ranking.calibrate) rank_options.spectral = measured;
    result.ranked_with = rank_options.spectral;
    result.weights = ranking.weights;
    result.expand = ranking.expand;
    result.shape = ranking.shape;
    result.diffuse = ranking.diffuse && ranking.weights == product_weights;
    result.upload_queries = ranking.upload_queries;
  }
  const auto start = Clock::now();
  // The product's ranking only: ablations rank by their own metric alone.
  std::optional<DiffusionGraph> graph;
  if (method == Method::spectral && ranking.diffuse && ranking.weights == product_weights)
    graph = collection_graph(spectral, rank_options, ranking.diffusion);
  std::unique_ptr<bool[]> relevant(new bool[models.size()]);
  for (std::size_t q = 0; q < models.size(); ++q) {
    if (class_size[models[q].label] < 2) continue;
    const auto hits = graph ? diffused_ranking(q, spectral, *graph, rank_options, ranking.upload_queries)
                            : ranked_all(method, q, rank_options, ranking.weights, signatures, spectral, shapedna, d2);
    std::size_t n = 0;
    for (const RankedHit& h : hits) {
      if (h.index == q) continue;
      const LabeledModel& other = models[h.index];
      relevant[n++] = other.label == models[q].label;
      if (other.source == models[q].source) {
        if (models[q].variant == Variant::original) {
          auto& [sum, count] = self[std::string(to_string(other.variant))];
          sum += h.score;
          ++count;
        }
      } else {
        auto& [sum, count] = other.label == models[q].label ? within : between;
        sum += h.score;
        ++count;
      }
    }
    const RetrievalMetrics m = query_metrics(std::span<const bool>(relevant.get(), n));
    all.push_back(m);
    by_class[models[q].label].push_back(m);
    by_variant[std::string(to_string(models[q].variant))].push_back(m);
  }
  const double seconds = ms_since(start) / 1000.0;
  const double n = static_cast<double>(models.size());
  result.pair_us = models.empty() ? 0.0 : seconds * 1e6 / (n * n);
  result.overall = mean_metrics(all);
  for (const auto& [label, ms] : by_class) result.per_class[label] = mean_metrics(ms);
  if (by_variant.size() > 1)
    for (const auto& [variant, ms] : by_variant) result.per_variant[variant] = mean_metrics(ms);
  for (const auto& [variant, sc] : self) result.self_similarity[variant] = sc.first / static_cast<double>(sc.second);
  if (within.second) result.within_class_similarity = within.first / static_cast<double>(within.second);
  if (between.second) result.between_class_similarity = between.first / static_cast<double>(between.second);
  if (method == Method::shapedna) result.calibration = shapedna_calibration(models, shapedna);
  return result;
}

Expected<EvalRun> run_evaluation(const EvalSettings& settings,
                                 const std::function<void(std::size_t done, std::size_t total)>& progress) {
  if (settings.methods.empty()) return make_error(ErrorCode::bad_parameter, "no method to evaluate");
  const auto wants = [&](Method m) {
    return std::find(settings.methods.begin(), settings.methods.end(), m) != settings.methods.end();
  };
  FeatureOptions features = settings.features;
  features.analyze.with_spectral = wants(Method::spectral);
  features.analyze.with_shapedna = wants(Method::shapedna);
  features.analyze.with_d2 = wants(Method::d2);
  auto rows = labeled_files(settings.labels, settings.dir, settings.class_column);
  if (!rows) return std::unexpected(rows.error());
  if (rows->empty()) return make_error(ErrorCode::parse_error, settings.labels.string() + " names no files");

  const auto wanted = [&](Variant v) {
    if (v == Variant::original) return true;
    if (!settings.paper_protocol) return false;
    if (settings.variants.empty()) return std::find(std::begin(all_variants), std::end(all_variants), v) != std::end(all_variants);
    return std::find(settings.variants.begin(), settings.variants.end(), v) != settings.variants.end();
  };
  std::vector<ExtractJob> jobs;
  std::vector<LabeledModel> candidates;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    for (const Variant v : every_variant) {
      if (!wanted(v)) continue;
      jobs.push_back(ExtractJob{(*rows)[r].file, v});
      candidates.push_back(LabeledModel{r, v, (*rows)[r].label, nullptr});
    }
  }

  EvalRun run;
  run.files = rows->size();
  const auto start = Clock::now();
  std::size_t done = 0;
  auto extracted = extract_all(jobs, features, [&] {
    if (progress) progress(++done, jobs.size());
  });
  run.extract_seconds = ms_since(start) / 1000.0;

  // Refused models leave the collection (and are listed); the rest is evaluated.
  run.features.reserve(jobs.size());
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!extracted[i]) {
      run.skipped.push_back({jobs[i], extracted[i].error()});
      continue;
    }
    run.cached += extracted[i]->cached ? 1 : 0;
    run.features.push_back(std::move(*extracted[i]));
    kept.push_back(i);
  }
  for (std::size_t k = 0; k < kept.size(); ++k) {
    LabeledModel m = candidates[kept[k]];
    m.features = &run.features[k];
    run.models.push_back(std::move(m));
  }
  if (run.models.size() < 2) return run;
  for (const auto& method : settings.methods)
    run.results.push_back(evaluate(method, run.models, settings.match, settings.spectral));
  return run;
}

}  // namespace topomatch::eval
