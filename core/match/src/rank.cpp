// Ranking a query against a collection: every entry is scored with
// Sim_model (paper section 4.2) or the D2 similarity, the k best are kept,
// best first, ties by ascending index so that equal inputs give equal lists.
// With k > 0 each thread keeps its own k best and skips the assignment of any
// model whose upper bound is below its current k-th score
// (similarity_bound.hpp); the result is the same as scoring everything.
#include "topomatch/match/rank.hpp"

#include "topomatch/match/d2_similarity.hpp"
#include "topomatch/match/shapedna_similarity.hpp"

#include "topomatch/base/run_on_threads.hpp"
#include "similarity_bound.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <thread>

namespace topomatch {

namespace {

/// Below this many entries a second thread costs more than it saves (thread
/// start-up is tens of microseconds, one match a few).
constexpr std::size_t parallel_threshold = 2048;

bool better(const RankedHit& x, const RankedHit& y) {
  if (x.score != y.score) return x.score > y.score;
  return x.index < y.index;
}

/// The k best of the hits offered, in a heap whose front is the worst kept.
class TopK {
public:
  explicit TopK(std::size_t k) : k_(k) { heap_.reserve(k); }
  /// Scores below this cannot enter any more.
  double floor() const {
    return heap_.size() < k_ ? -std::numeric_limits<double>::infinity() : heap_.front().score;
  }
  void offer(const RankedHit& hit) {
    if (heap_.size() < k_) {
      heap_.push_back(hit);
      std::push_heap(heap_.begin(), heap_.end(), better);
    } else if (better(hit, heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), better);
      heap_.back() = hit;
      std::push_heap(heap_.begin(), heap_.end(), better);
    }
  }
  std::vector<RankedHit>& hits() { return heap_; }

private:
  std::size_t k_;
  std::vector<RankedHit> heap_;
};

/// Threads for a pass over n entries.
unsigned threads_for(std::size_t n, const RankOptions& options) {
  if (n < parallel_threshold) return 1;
  const unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::min<std::size_t>(threads, n / (parallel_threshold / 2) + 1));
}

/// `score_one(i, floor)` returns the hit of entry i, or nullopt when its
/// score is certainly below `floor`.
template <class ScoreOne>
std::vector<RankedHit> ranked(std::size_t n, const RankOptions& options, ScoreOne score_one) {
  const std::size_t k = options.k == 0 ? n : std::min(options.k, n);
  if (k == 0) return {};
  const unsigned threads = threads_for(n, options);

  std::vector<TopK> best(threads, TopK(k));
  auto score_range = [&](unsigned t, std::size_t begin, std::size_t end) {
    TopK& top = best[t];
    for (std::size_t i = begin; i < end; ++i) {
      if (auto hit = score_one(i, top.floor())) {
        hit->index = i;
        top.offer(*hit);
      }
    }
  };
  const std::size_t chunk = (n + threads - 1) / threads;
  run_on_threads(threads, [&](unsigned t) { score_range(t, std::min(n, t * chunk), std::min(n, (t + 1) * chunk)); });
  std::vector<RankedHit> hits = std::move(best[0].hits());
  for (unsigned t = 1; t < threads; ++t) hits.insert(hits.end(), best[t].hits().begin(), best[t].hits().end());
  std::sort(hits.begin(), hits.end(), better);
  hits.resize(std::min(k, hits.size()));
  return hits;
}

}  // namespace

std::vector<RankedHit> rank(const Signature& query, std::span<const Signature> collection,
                            const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i, double floor) -> std::optional<RankedHit> {
    const auto m = model_similarity_at_least(query, collection[i], options.match, floor);
    if (!m) return std::nullopt;
    return RankedHit{i, m->score, {m->saddle_score, m->maximum_score, 0.0}, m->score};
  });
}

std::vector<RankedHit> rank_d2(const D2Descriptor& query, std::span<const D2Descriptor> collection,
                               const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i, double) -> std::optional<RankedHit> {
    const double score = d2_similarity(query, collection[i]);
    return RankedHit{i, score, {}, score};
  });
}

namespace {

/// D' of an entry at fused distance d from the query: (d + D(n, x)) / 2, or
/// d / 2 for a copy of the query (d <= spectral_copy_distance), whose
/// distance to the neighbour is then not computed (`to_neighbour()` gives it).
template <class ToNeighbour>
double expanded_distance(double d, ToNeighbour&& to_neighbour) {
  return d <= spectral_copy_distance ? 0.5 * d : 0.5 * (d + to_neighbour());
}

/// D(a, b) as the options rank: their metric, or the product's D.
double metric_distance(const SpectralSignature& a, const SpectralSignature& b, const RankOptions& options) {
  return options.spectral_metric ? options.spectral_metric(a, b) : spectral_distance(a, b, options.spectral);
}

std::vector<RankedHit> rank_spectral_plain(const SpectralSignature& query, const SpectralCollection& collection,
                                           const RankOptions& options) {
  const double tau = options.spectral.tau;
  return ranked(collection.size(), options, [&](std::size_t i, double) -> std::optional<RankedHit> {
    if (options.spectral_metric) {
      const double score = std::exp(-options.spectral_metric(query, collection[i]) / tau);
      return RankedHit{i, score, {}, score};
    }
    const SpectralScores s = spectral_scores(query, collection[i], options.spectral);
    return RankedHit{i, s.score, {s.spectrum, s.shapedna, s.hks}, s.score, s.affine};
  });
}

/// D(query, x) for every entry, on both cores for large collections.
std::vector<double> spectral_distances(const SpectralSignature& query, const SpectralCollection& collection,
                                       const RankOptions& options) {
  const std::size_t n = collection.size();
  std::vector<double> out(n);
  const unsigned threads = threads_for(n, options);
  const std::size_t chunk = (n + threads - 1) / threads;
  run_on_threads(threads, [&](unsigned t) {
    for (std::size_t i = std::min(n, t * chunk); i < std::min(n, (t + 1) * chunk); ++i)
      out[i] = metric_distance(query, collection[i], options);
  });
  return out;
}

std::optional<SpectralNeighbour> nearest_of(std::span<const double> distances) {
  std::optional<SpectralNeighbour> best;
  for (std::size_t i = 0; i < distances.size(); ++i)
    if (distances[i] > spectral_copy_distance && (!best || distances[i] < best->distance))
      best = SpectralNeighbour{i, distances[i]};
  return best;
}

/// The three global terms compare vectors of these lengths; the fused
/// distance is a metric only among signatures whose lengths agree.
bool same_lengths(const SpectralSignature& a, const SpectralSignature& b) {
  return a.log_spectrum.size() == b.log_spectrum.size() && a.eigenvalues.size() == b.eigenvalues.size() &&
         a.hks.size() == b.hks.size() && a.affine_log_spectrum.size() == b.affine_log_spectrum.size() &&
         a.affine_eigenvalues.size() == b.affine_eigenvalues.size() && a.affine_hks.size() == b.affine_hks.size();
}

/// The product's D' >= this for an entry at D(q, x) = d, where q, its
/// neighbour n and x have equal lengths. Among such signatures each copy's
/// distance is a metric (a sum of L1 and weighted L2 distances): without
/// affine copies D(n, x) >= |d - D(q, n)|; with them D is the smaller of two
/// metrics, one per copy, and d is at most each copy's distance from q to x,
/// so each copy's triangle inequality gives D_f(n, x) >= d - D_f(q, n), and
/// `reach` is the larger of the D_f(q, n). With n near the query the bound is
/// tight and spares the second comparison of most entries.
class ExpansionBound {
public:
  ExpansionBound(const SpectralSignature& query, const SpectralSignature& neighbour, double distance,
                 const SpectralCalibration& c)
      : canonical_only_(!query.has_affine()), distance_(distance) {
    if (!canonical_only_) {
      const SpectralScores s = spectral_scores(query, neighbour, c);
      reach_ = std::max(s.canonical_distance, s.affine_distance);
    }
  }
  double operator()(double d) const {
    const double to_neighbour = canonical_only_ ? std::fabs(d - distance_) : std::max(0.0, d - reach_);
    return 0.5 * (d + to_neighbour);
  }

private:
  bool canonical_only_;
  double distance_;
  double reach_ = 0.0;
};

/// Ranked by -D' first, so that the k-th best so far bounds the rest (the
/// product's D only, ExpansionBound); then the hits kept get their
/// exponentials, terms and direct scores.
std::vector<RankedHit> rank_spectral_expanded(const SpectralSignature& query, const std::optional<SpectralNeighbour>& n,
                                              std::span<const double> distances, const SpectralCollection& collection,
                                              const RankOptions& options) {
  assert(distances.size() == collection.size());
  const SpectralCalibration& c = options.spectral;
  const SpectralSignature* neighbour = n ? &collection[n->index] : nullptr;
  const bool prune = neighbour && !options.spectral_metric && same_lengths(query, *neighbour);
  const std::optional<ExpansionBound> bound =
      prune ? std::optional<ExpansionBound>(std::in_place, query, *neighbour, n->distance, c) : std::nullopt;
  // Lowered by far more than rounding can move it.
  constexpr double slack = 1.0 - 1e-9;
  auto hits = ranked(collection.size(), options, [&](std::size_t i, double floor) -> std::optional<RankedHit> {
    const double d = distances[i];
    if (!neighbour) return RankedHit{i, -d, {}, 0.0};
    // A copy of the query, at D' = d / 2, is below every other entry's
    // D' >= D(q, x) / 2: copies come first (an exact one at score 1), in the
    // order of d, and are never pruned.
    if (bound && d > spectral_copy_distance && same_lengths(query, collection[i]) && -(*bound)(d) * slack < floor)
      return std::nullopt;
    return RankedHit{
        i, -expanded_distance(d, [&] { return metric_distance(*neighbour, collection[i], options); }), {}, 0.0};
  });
  for (RankedHit& h : hits) {
    h.score = std::exp(h.score / c.tau);
    if (options.spectral_metric) {
      h.direct = std::exp(-distances[h.index] / c.tau);
      continue;
    }
    const SpectralScores s = spectral_scores(query, collection[h.index], c);
    h.terms = {s.spectrum, s.shapedna, s.hks};
    h.direct = s.score;
    h.affine = s.affine;
  }
  return hits;
}

}  // namespace

std::optional<SpectralNeighbour> spectral_neighbour(const SpectralSignature& query, const SpectralCollection& collection,
                                                    const RankOptions& options) {
  return nearest_of(spectral_distances(query, collection, options));
}

std::vector<RankedHit> rank_spectral(const SpectralSignature& query, const SpectralCollection& collection,
                                     const RankOptions& options) {
  if (!options.expand) return rank_spectral_plain(query, collection, options);
  const auto distances = spectral_distances(query, collection, options);
  return rank_spectral_expanded(query, nearest_of(distances), distances, collection, options);
}

std::vector<RankedHit> rank_spectral(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                     const RankOptions& options) {
  return rank_spectral(query, SpectralCollection(collection), options);
}

std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i, double) -> std::optional<RankedHit> {
    const double score = shapedna_similarity(query, collection[i]);
    return RankedHit{i, score, {}, score};
  });
}

}  // namespace topomatch
