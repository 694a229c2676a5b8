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
#include <unordered_map>
#include <unordered_set>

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

/// D(a, b) as the options rank: their metric, or the product's D.
double metric_distance(const SpectralSignature& a, const SpectralSignature& b, const RankOptions& options) {
  return options.spectral_metric ? options.spectral_metric(a, b) : spectral_distance(a, b, options.spectral);
}

/// The query's distances to every entry: the spectral one D_s (the options'
/// metric where they have one) and the one ranked by, D_s through the
/// query's shape gate (the same where the gate is shut).
struct QueryDistances {
  std::vector<double> spectral;
  std::vector<double> ranked;
  ShapeGate gate;

  /// A pair's ranked distance under this query's gate.
  double ranked_of(const SpectralSignature& a, const SpectralSignature& b, double spectral_d) const {
    return gate.open() && spectral_d > gate.threshold ? gate(spectral_d, shape_distance(a.shape, b.shape)) : spectral_d;
  }
};

/// Among the distances beyond copies: the one at position `rank` (the
/// largest where there are fewer) and the median; nullopt where there is none.
struct DistanceStats {
  double kth = 0.0, median = 0.0;
};
std::optional<DistanceStats> distance_stats(std::span<const double> distances, std::size_t rank) {
  std::vector<double> beyond;
  beyond.reserve(distances.size());
  for (const double d : distances)
    if (d > spectral_copy_distance && std::isfinite(d)) beyond.push_back(d);
  if (beyond.empty()) return std::nullopt;
  DistanceStats out;
  const auto mid = beyond.begin() + static_cast<std::ptrdiff_t>(beyond.size() / 2);
  std::nth_element(beyond.begin(), mid, beyond.end());
  out.median = *mid;
  const auto at = beyond.begin() + static_cast<std::ptrdiff_t>(std::min(rank, beyond.size()) - 1);
  std::nth_element(beyond.begin(), at, beyond.end());
  out.kth = *at;
  return out;
}

/// Entries left out (spectral_neighbourhood's `exclude`) are at +infinity.
QueryDistances query_distances(const SpectralSignature& query, const SpectralCollection& collection,
                               const RankOptions& options, std::span<const std::size_t> exclude = {}) {
  const auto excluded = [&](std::size_t i) { return std::find(exclude.begin(), exclude.end(), i) != exclude.end(); };
  const std::size_t n = collection.size();
  QueryDistances out;
  out.spectral.resize(n);
  const unsigned threads = threads_for(n, options);
  const std::size_t chunk = (n + threads - 1) / threads;
  run_on_threads(threads, [&](unsigned t) {
    for (std::size_t i = std::min(n, t * chunk); i < std::min(n, (t + 1) * chunk); ++i)
      out.spectral[i] = excluded(i) ? std::numeric_limits<double>::infinity()
                                     : metric_distance(query, collection[i], options);
  });
  // Ablations rank by their own metric alone.
  if (!options.spectral_metric && !query.shape.empty() && options.shape.rank > 0)
    if (const auto near = distance_stats(out.spectral, options.shape.rank))
      out.gate = shape_gate(near->kth, near->median, options.shape, options.spectral);
  if (!out.gate.open()) {
    out.ranked = out.spectral;
    return out;
  }
  out.ranked.resize(n);
  run_on_threads(threads, [&](unsigned t) {
    for (std::size_t i = std::min(n, t * chunk); i < std::min(n, (t + 1) * chunk); ++i)
      out.ranked[i] = excluded(i) ? out.spectral[i] : out.ranked_of(query, collection[i], out.spectral[i]);
  });
  return out;
}

/// The k smallest finite values of distance(i), ascending, ties by position.
template <class Distance>
std::vector<GraphEdge> nearest_edges(std::size_t n, std::size_t k, Distance distance) {
  std::vector<std::pair<double, std::size_t>> all;
  all.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (const double d = distance(i); std::isfinite(d)) all.emplace_back(d, i);
  const std::size_t kept = std::min(k, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kept), all.end());
  std::vector<GraphEdge> out;
  out.reserve(kept);
  for (std::size_t i = 0; i < kept; ++i)
    out.push_back({static_cast<std::uint32_t>(all[i].second), static_cast<float>(all[i].first)});
  return out;
}

/// The hit's per-term scores, direct score and affine flag, of the query alone.
void describe_hit(RankedHit& h, const SpectralSignature& query, const SpectralSignature& entry, double ranked,
                  const RankOptions& options) {
  const SpectralCalibration& c = options.spectral;
  h.direct = std::exp(-ranked / c.tau);
  if (options.spectral_metric) return;
  const SpectralScores s = spectral_scores(query, entry, c);
  const double shape = query.shape.empty() || entry.shape.empty()
                           ? 0.0
                           : std::exp(-(shape_distance(query.shape, entry.shape) / c.shape) / c.tau);
  h.terms = {s.spectrum, s.shapedna, s.hks, shape};
  h.affine = s.affine;
}

std::vector<RankedHit> rank_spectral_plain(const SpectralSignature& query, const QueryDistances& d,
                                           const SpectralCollection& collection, const RankOptions& options) {
  auto hits = ranked(collection.size(), options, [&](std::size_t i, double) -> std::optional<RankedHit> {
    return RankedHit{i, -d.ranked[i], {}, 0.0};
  });
  for (RankedHit& h : hits) {
    describe_hit(h, query, collection[h.index], d.ranked[h.index], options);
    h.score = h.direct;
  }
  return hits;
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

/// A lower bound on D_s(n, x), the spectral distance of the query's neighbour
/// n to an entry x at D_s(q, x) = d, where q, n and x have equal lengths.
/// Among such signatures each copy's distance is a metric (a sum of L1 and
/// weighted L2 distances): without affine copies D_s(n, x) >= |d - D_s(q, n)|;
/// with them D_s is the smaller of two metrics, one per copy, and d is at
/// most each copy's distance from q to x, so each copy's triangle inequality
/// gives D_f(n, x) >= d - D_f(q, n), and `reach` is the larger of the
/// D_f(q, n). The shape gate only adds to a distance, so the bound holds for
/// the ranked distance too. With n near the query the bound is tight and
/// spares the second comparison of most entries.
class NeighbourBound {
public:
  NeighbourBound(const SpectralSignature& query, const SpectralSignature& neighbour, double distance,
                 const SpectralCalibration& c)
      : canonical_only_(!query.has_affine()), distance_(distance) {
    if (!canonical_only_) {
      const SpectralScores s = spectral_scores(query, neighbour, c);
      reach_ = std::max(s.canonical_distance, s.affine_distance);
    }
  }
  double operator()(double d) const { return canonical_only_ ? std::fabs(d - distance_) : std::max(0.0, d - reach_); }

private:
  bool canonical_only_;
  double distance_;
  double reach_ = 0.0;
};

/// Entry x at ranked distance d from the query is ranked by D' = (d + D(n, x))
/// / 2, D(n, x) the neighbour's ranked distance under the query's gate, or by
/// d / 2 for a copy of the query (d <= spectral_copy_distance). Ranked by -D'
/// first, so that the k-th best so far bounds the rest (the product's D only,
/// NeighbourBound); then the hits kept get their exponentials, terms and
/// direct scores.
std::vector<RankedHit> rank_spectral_expanded(const SpectralSignature& query, const QueryDistances& d,
                                              const SpectralCollection& collection, const RankOptions& options) {
  assert(d.ranked.size() == collection.size());
  const SpectralCalibration& c = options.spectral;
  const std::optional<SpectralNeighbour> n = nearest_of(d.ranked);
  const SpectralSignature* neighbour = n ? &collection[n->index] : nullptr;
  const bool prune = neighbour && !options.spectral_metric && same_lengths(query, *neighbour);
  const std::optional<NeighbourBound> bound =
      prune ? std::optional<NeighbourBound>(std::in_place, query, *neighbour, d.spectral[n->index], c) : std::nullopt;
  // Lowered by far more than rounding can move it.
  constexpr double slack = 1.0 - 1e-9;
  auto hits = ranked(collection.size(), options, [&](std::size_t i, double floor) -> std::optional<RankedHit> {
    const double ranked_d = d.ranked[i];
    if (!neighbour) return RankedHit{i, -ranked_d, {}, 0.0};
    // A copy of the query, at D' = d / 2, is below every other entry's
    // D' >= d / 2: copies come first (an exact one at score 1), in the
    // order of d, and are never pruned.
    if (ranked_d <= spectral_copy_distance) return RankedHit{i, -0.5 * ranked_d, {}, 0.0};
    if (bound && same_lengths(query, collection[i]) && -0.5 * (ranked_d + (*bound)(d.spectral[i])) * slack < floor)
      return std::nullopt;
    const double to_neighbour = metric_distance(*neighbour, collection[i], options);
    return RankedHit{i, -0.5 * (ranked_d + d.ranked_of(*neighbour, collection[i], to_neighbour)), {}, 0.0};
  });
  for (RankedHit& h : hits) {
    h.score = std::exp(h.score / c.tau);
    describe_hit(h, query, collection[h.index], d.ranked[h.index], options);
  }
  return hits;
}

}  // namespace

std::optional<SpectralNeighbour> spectral_neighbour(const SpectralSignature& query, const SpectralCollection& collection,
                                                    const RankOptions& options) {
  return nearest_of(query_distances(query, collection, options).ranked);
}

std::vector<RankedHit> rank_spectral(const SpectralSignature& query, const SpectralCollection& collection,
                                     const RankOptions& options) {
  const QueryDistances d = query_distances(query, collection, options);
  return options.expand ? rank_spectral_expanded(query, d, collection, options)
                        : rank_spectral_plain(query, d, collection, options);
}

std::vector<RankedHit> rank_spectral(const SpectralSignature& query, std::span<const SpectralSignature> collection,
                                     const RankOptions& options) {
  return rank_spectral(query, SpectralCollection(collection), options);
}

namespace {

/// The query's Neighbourhood (positions as nodes) from its distances.
Neighbourhood neighbourhood_of(const SpectralSignature& query, const QueryDistances& d,
                               const SpectralCollection& collection, std::size_t k, const RankOptions& options) {
  Neighbourhood out;
  out.openness = d.gate.openness;
  out.spectral = nearest_edges(collection.size(), k, [&](std::size_t i) { return d.ranked[i]; });
  if (!query.shape.empty() && !options.spectral_metric) {
    const double c = options.spectral.shape;
    // The k nearest so far (a max-heap): an entry whose harmonics alone are
    // beyond the k-th cannot enter, and its light field is not compared.
    std::vector<double> nearest;
    out.shape = nearest_edges(collection.size(), k, [&](std::size_t i) {
      const SpectralSignature& e = collection[i];
      if (!std::isfinite(d.spectral[i]) || e.shape.size() != query.shape.size()) return std::numeric_limits<double>::infinity();
      const double bound = nearest.size() == k ? nearest.front() : std::numeric_limits<double>::infinity();
      const double x = shape_distance_within(query.shape, e.shape, bound);
      if (x < bound) {
        if (nearest.size() == k) {
          std::pop_heap(nearest.begin(), nearest.end());
          nearest.pop_back();
        }
        nearest.push_back(x);
        std::push_heap(nearest.begin(), nearest.end());
      }
      return x / c;
    });
  }
  return out;
}

}  // namespace

Neighbourhood spectral_neighbourhood(const SpectralSignature& query, const SpectralCollection& collection,
                                     std::size_t k, const RankOptions& options,
                                     std::span<const std::size_t> exclude) {
  return neighbourhood_of(query, query_distances(query, collection, options, exclude), collection, k, options);
}

std::vector<RankedHit> rank_spectral_diffused(const SpectralSignature& query, const SpectralCollection& collection,
                                              const SpectralGraphView& view, const RankOptions& options,
                                              std::span<const std::size_t> exclude, std::uint32_t exclude_slot) {
  const QueryDistances d = query_distances(query, collection, options, exclude);
  std::vector<RankedHit> direct = options.expand ? rank_spectral_expanded(query, d, collection, options)
                                                 : rank_spectral_plain(query, d, collection, options);
  std::erase_if(direct, [&](const RankedHit& h) { return !std::isfinite(d.spectral[h.index]); });
  if (!view.graph) return direct;
  const DiffusionGraph& graph = *view.graph;
  Neighbourhood seeds = neighbourhood_of(query, d, collection, graph.options().neighbours, options);
  for (auto* list : {&seeds.spectral, &seeds.shape})
    for (GraphEdge& e : *list) e.node = view.slot_of(e.node);
  std::unordered_set<std::uint32_t> described;
  for (RankedHit& h : direct) {
    h.index = view.slot_of(h.index);
    described.insert(static_cast<std::uint32_t>(h.index));
  }
  std::erase_if(direct, [&](const RankedHit& h) { return h.index == exclude_slot; });
  const std::size_t k = options.k;
  std::vector<RankedHit> hits = merged_ranking(diffuse(graph, seeds, k == 0 ? 0 : k + 1, exclude_slot), direct, k);
  // Hits the walk reached beyond the direct ranking are described here; those
  // whose model is gone are dropped.
  std::vector<RankedHit> kept;
  kept.reserve(hits.size());
  for (RankedHit& h : hits) {
    const SpectralSignature* entry = view.entry_of(static_cast<std::uint32_t>(h.index));
    if (!entry) continue;
    if (!described.count(static_cast<std::uint32_t>(h.index))) {
      const double spectral_d = metric_distance(query, *entry, options);
      describe_hit(h, query, *entry, d.ranked_of(query, *entry, spectral_d), options);
    }
    kept.push_back(std::move(h));
  }
  return kept;
}

std::vector<RankedHit> merged_ranking(std::span<const DiffusedScore> diffused, std::span<const RankedHit> direct,
                                      std::size_t k) {
  if (diffused.empty()) {  // nothing reached (no seed in the graph): the query alone
    const std::size_t n = k == 0 ? direct.size() : std::min(k, direct.size());
    return std::vector<RankedHit>(direct.begin(), direct.begin() + static_cast<std::ptrdiff_t>(n));
  }
  std::unordered_map<std::size_t, const RankedHit*> by_index;
  by_index.reserve(direct.size());
  for (const RankedHit& h : direct) by_index.emplace(h.index, &h);
  const std::size_t total = k == 0 ? diffused.size() + direct.size() : k;
  std::vector<RankedHit> out;
  out.reserve(std::min(total, diffused.size() + direct.size()));
  const double top = diffused.front().score;
  const double scale = direct.empty() || !(top > 0.0) ? 0.0 : direct.front().score / top;
  std::unordered_set<std::size_t> taken;
  for (const DiffusedScore& d : diffused) {
    if (out.size() == total) break;
    RankedHit h;
    if (const auto it = by_index.find(d.node); it != by_index.end()) h = *it->second;
    h.index = d.node;
    h.score = d.score * scale;
    h.via.assign(d.via.begin(), d.via.end());
    h.diffused = true;
    taken.insert(d.node);
    out.push_back(std::move(h));
  }
  for (const RankedHit& h : direct) {
    if (out.size() == total) break;
    if (taken.count(h.index)) continue;
    RankedHit rest = h;
    rest.score = 0.0;
    out.push_back(std::move(rest));
  }
  // The direct ranking's first keeps its place: the collection re-orders
  // what follows the query's nearest model, never that model itself.
  if (!direct.empty() && !out.empty()) {
    const auto it = std::find_if(out.begin(), out.end(), [&](const RankedHit& h) { return h.index == direct.front().index; });
    if (it != out.end()) {
      it->score = std::max(it->score, out.front().score);
      std::rotate(out.begin(), it, it + 1);
    } else {
      out.insert(out.begin(), direct.front());
      if (out.size() > total) out.pop_back();
    }
  }
  return out;
}

std::vector<RankedHit> rank_shapedna(const ShapeDnaDescriptor& query, std::span<const ShapeDnaDescriptor> collection,
                                     const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i, double) -> std::optional<RankedHit> {
    const double score = shapedna_similarity(query, collection[i]);
    return RankedHit{i, score, {}, score};
  });
}

}  // namespace topomatch
