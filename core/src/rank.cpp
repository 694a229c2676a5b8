// Ranking a query against a collection (issue 4): every entry is scored with
// Sim_model (paper section 4.2) or the D2 similarity, then the k best are kept,
// best first, ties by ascending index so that equal inputs give equal lists.
#include "topomatch/rank.hpp"

#include <algorithm>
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

template <class ScoreOne>
std::vector<RankedHit> ranked(std::size_t n, const RankOptions& options, ScoreOne score_one) {
  std::vector<RankedHit> hits(n);
  auto score_range = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      hits[i] = score_one(i);
      hits[i].index = i;
    }
  };
  unsigned threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, n / (parallel_threshold / 2) + 1));
  if (n < parallel_threshold || threads <= 1) {
    score_range(0, n);
  } else {
    std::vector<std::jthread> workers;
    const std::size_t chunk = (n + threads - 1) / threads;
    for (unsigned t = 1; t < threads; ++t) {
      const std::size_t begin = std::min(n, t * chunk), end = std::min(n, begin + chunk);
      workers.emplace_back(score_range, begin, end);
    }
    score_range(0, std::min(n, chunk));
  }
  const std::size_t k = options.k == 0 ? n : std::min(options.k, n);
  std::partial_sort(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(k), hits.end(), better);
  hits.resize(k);
  return hits;
}

}  // namespace

std::vector<RankedHit> rank(const Signature& query, std::span<const Signature> collection,
                            const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i) {
    const ModelMatch m = model_similarity(query, collection[i], options.match);
    return RankedHit{i, m.score, m.saddle_score, m.maximum_score};
  });
}

std::vector<RankedHit> rank_d2(const D2Descriptor& query, std::span<const D2Descriptor> collection,
                               const RankOptions& options) {
  return ranked(collection.size(), options, [&](std::size_t i) {
    return RankedHit{i, d2_similarity(query, collection[i]), 0.0, 0.0};
  });
}

}  // namespace topomatch
