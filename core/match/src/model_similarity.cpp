// Paper section 4: Sim_tp of two topological points (4.1) and Sim_model of two
// descriptors through the MWMCB matching of each point type (4.2).
//
// L2norm (our definition; the paper leaves it open): each V(t) is scaled to
// unit sum when the Signature is built, which makes it a distribution of
// curvature over the geodesic bands independent of mesh resolution, and
// L2norm(V1, V2) = |V1 - V2|_2 / sqrt(2), the largest L2 distance two
// non-negative unit-sum vectors can have. So Sim_tp lies in [0, 1].
#include "topomatch/match/model_similarity.hpp"

#include "topomatch/match/assignment.hpp"
#include "similarity_bound.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>

namespace topomatch {

namespace {

constexpr float inv_sqrt2 = 0.70710678118654752f;

/// Sim_tp of two packed points [g_norm, V_1..V_n].
inline double point_similarity(const float* a, const float* b, std::size_t bands, double wt) {
  const float dg = std::fabs(a[0] - b[0]);
  // Four running sums let the compiler keep several lanes busy without
  // -ffast-math; the order of the additions is fixed, so Sim_tp(a, b) and
  // Sim_tp(b, a) stay bit-identical.
  float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
  std::size_t i = 1;
  for (; i + 3 <= bands; i += 4) {
    const float d0 = a[i] - b[i], d1 = a[i + 1] - b[i + 1], d2 = a[i + 2] - b[i + 2], d3 = a[i + 3] - b[i + 3];
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
  }
  for (; i <= bands; ++i) {
    const float d = a[i] - b[i];
    s0 += d * d;
  }
  const float d2 = (s0 + s1) + (s2 + s3);
  const double dist = wt * dg + (1.0 - wt) * (std::sqrt(d2) * inv_sqrt2);
  return std::clamp(1.0 - dist, 0.0, 1.0);
}

/// One point type of a pair of signatures: the Sim_tp matrix, then its matching.
struct PointSetProblem {
  const std::vector<float>* a = nullptr;
  const std::vector<std::uint32_t>* a_points = nullptr;
  const std::vector<float>* b = nullptr;
  const std::vector<std::uint32_t>* b_points = nullptr;
  PointKind kind = PointKind::maximum;
  std::vector<double> weights;
  std::vector<std::int32_t> row_to_column;

  std::size_t na() const { return a_points->size(); }
  std::size_t nb() const { return b_points->size(); }
  bool trivial() const { return na() == 0 || nb() == 0; }
  /// Sim_pointset of the empty cases: 1 when both are empty, 0 when one is.
  double trivial_score() const { return na() == 0 && nb() == 0 ? 1.0 : 0.0; }
  /// min/max of the sizes: the bound of Sim_pointset when every pair scores 1.
  double count_bound() const {
    return trivial() ? trivial_score() : static_cast<double>(std::min(na(), nb())) / static_cast<double>(std::max(na(), nb()));
  }

  /// Fills the Sim_tp matrix and, with `with_bound`, returns an upper bound of
  /// Sim_pointset: each point is matched at most once, at best to its most
  /// similar partner (else 1).
  double fill(std::size_t bands, double wt, bool with_bound) {
    if (trivial()) return trivial_score();
    const std::size_t n = na(), m = nb(), stride = bands + 1;
    weights.resize(n * m);
    double bound_rows = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double row_best = 0.0;
      for (std::size_t j = 0; j < m; ++j) {
        const double x = point_similarity(&(*a)[i * stride], &(*b)[j * stride], bands, wt);
        weights[i * m + j] = x;
        row_best = std::max(row_best, x);
      }
      bound_rows += row_best;
    }
    if (!with_bound) return 1.0;
    // Every weight is >= 0, so the column maxima bound c(M) too; the smaller
    // sum is the tighter bound.
    double bound_cols = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      double col_best = 0.0;
      for (std::size_t i = 0; i < n; ++i) col_best = std::max(col_best, weights[i * m + j]);
      bound_cols += col_best;
    }
    return std::min(1.0, std::min(bound_rows, bound_cols) / static_cast<double>(std::max(n, m)));
  }

  /// Sim_pointset = c(M) / max(|A|, |B|) after fill().
  double solve(AssignmentWorkspace& workspace, std::vector<PointMatch>* pairs) {
    if (trivial()) return trivial_score();
    const std::size_t n = na(), m = nb();
    row_to_column.resize(n);
    const double total = max_weight_assignment(weights, n, m, row_to_column, workspace);
    if (pairs) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::int32_t j = row_to_column[i];
        if (j < 0) continue;
        pairs->push_back(PointMatch{(*a_points)[i], (*b_points)[static_cast<std::size_t>(j)], kind,
                                    weights[i * m + static_cast<std::size_t>(j)]});
      }
    }
    return std::clamp(total / static_cast<double>(std::max(n, m)), 0.0, 1.0);
  }
};

struct Scratch {
  PointSetProblem maxima, saddles;
  AssignmentWorkspace workspace;
};

/// Bounds are compared with this slack so that rounding in the sums can never
/// prune a model whose exact score reaches the floor.
constexpr double bound_slack = 1e-9;

std::optional<ModelMatch> similarity_at_least(const Signature& a, const Signature& b, const MatchOptions& options,
                                              double floor, bool with_pairs) {
  assert(a.bands == b.bands);
  assert(options.wt >= 0.0 && options.wt <= 1.0 && options.ws >= 0.0 && options.ws <= 1.0);
  thread_local Scratch scratch;
  PointSetProblem& mx = scratch.maxima;
  PointSetProblem& sd = scratch.saddles;
  mx.a = &a.maxima, mx.a_points = &a.maxima_points, mx.b = &b.maxima, mx.b_points = &b.maxima_points;
  mx.kind = PointKind::maximum;
  sd.a = &a.saddles, sd.a_points = &a.saddle_points, sd.b = &b.saddles, sd.b_points = &b.saddle_points;
  sd.kind = PointKind::saddle;
  auto combined = [&](double saddle, double maximum) { return options.ws * saddle + (1.0 - options.ws) * maximum; };

  // Cheapest bound first (point counts), then the matrices' row maxima; the
  // assignment, which dominates the cost, runs only when the model can still
  // reach the floor.
  // Every score is >= 0, so a floor <= 0 needs no bound at all.
  const bool bounded = floor > 0.0;
  if (bounded && combined(sd.count_bound(), mx.count_bound()) + bound_slack < floor) return std::nullopt;
  const double mx_bound = mx.fill(a.bands, options.wt, bounded);
  const double sd_bound = sd.fill(a.bands, options.wt, bounded);
  if (bounded && combined(sd_bound, mx_bound) + bound_slack < floor) return std::nullopt;

  ModelMatch m;
  std::vector<PointMatch>* pairs = with_pairs ? &m.pairs : nullptr;
  m.maximum_score = mx.solve(scratch.workspace, pairs);
  m.saddle_score = sd.solve(scratch.workspace, pairs);
  m.score = std::clamp(combined(m.saddle_score, m.maximum_score), 0.0, 1.0);
  return m;
}

}  // namespace

ModelMatch model_similarity(const Signature& a, const Signature& b, const MatchOptions& options,
                            bool with_pairs) {
  return *similarity_at_least(a, b, options, -1.0, with_pairs);
}

std::optional<ModelMatch> model_similarity_at_least(const Signature& a, const Signature& b,
                                                    const MatchOptions& options, double floor) {
  return similarity_at_least(a, b, options, floor, false);
}

}  // namespace topomatch
