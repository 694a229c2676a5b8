// Paper section 4: Sim_tp of two topological points (4.1) and Sim_model of two
// descriptors through the MWMCB matching of each point type (4.2).
//
// L2norm (our definition; the paper leaves it open): each V(t) is scaled to
// unit sum when the Signature is built, which makes it a distribution of
// curvature over the geodesic bands independent of mesh resolution, and
// L2norm(V1, V2) = |V1 - V2|_2 / sqrt(2), the largest L2 distance two
// non-negative unit-sum vectors can have. So Sim_tp lies in [0, 1].
#include "topomatch/similarity.hpp"

#include "topomatch/assignment.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace topomatch {

namespace {

constexpr float inv_sqrt2 = 0.70710678118654752f;

void append_point(std::vector<float>& out, const TopoPoint& p, std::size_t bands) {
  out.push_back(static_cast<float>(std::clamp(p.g_norm, 0.0, 1.0)));
  double sum = 0.0;
  for (std::size_t i = 0; i < bands; ++i) sum += std::max(0.0, i < p.curvature.size() ? p.curvature[i] : 0.0);
  // A point whose bands are all zero keeps a zero vector: its distance to any
  // distribution is then at most 1/sqrt(2), still inside the bound.
  const double scale = sum > 0.0 ? 1.0 / sum : 0.0;
  for (std::size_t i = 0; i < bands; ++i) {
    const double x = i < p.curvature.size() ? std::max(0.0, p.curvature[i]) : 0.0;
    out.push_back(static_cast<float>(x * scale));
  }
}

/// Sim_tp of two packed points [g_norm, V_1..V_n].
inline double point_similarity(const float* a, const float* b, std::size_t bands, double wt) {
  const float dg = std::fabs(a[0] - b[0]);
  float d2 = 0.0f;
  for (std::size_t i = 1; i <= bands; ++i) {
    const float d = a[i] - b[i];
    d2 += d * d;
  }
  const double dist = wt * dg + (1.0 - wt) * (std::sqrt(d2) * inv_sqrt2);
  return std::clamp(1.0 - dist, 0.0, 1.0);
}

struct Scratch {
  std::vector<double> weights;
  std::vector<std::int32_t> row_to_column;
  AssignmentWorkspace workspace;
};

/// Sim_pointset(A, B) = c(M) / max(|A|, |B|); 1 when both are empty, 0 when one is.
double point_set_similarity(const std::vector<float>& a, const std::vector<std::uint32_t>& a_points,
                            const std::vector<float>& b, const std::vector<std::uint32_t>& b_points,
                            std::size_t bands, double wt, PointKind kind, Scratch& s,
                            std::vector<PointMatch>* pairs) {
  const std::size_t na = a_points.size(), nb = b_points.size();
  if (na == 0 && nb == 0) return 1.0;
  if (na == 0 || nb == 0) return 0.0;
  const std::size_t stride = bands + 1;
  s.weights.resize(na * nb);
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      s.weights[i * nb + j] = point_similarity(&a[i * stride], &b[j * stride], bands, wt);
  s.row_to_column.resize(na);
  const double total = max_weight_assignment(s.weights, na, nb, s.row_to_column, s.workspace);
  if (pairs) {
    for (std::size_t i = 0; i < na; ++i) {
      const std::int32_t j = s.row_to_column[i];
      if (j < 0) continue;
      pairs->push_back(PointMatch{a_points[i], b_points[static_cast<std::size_t>(j)], kind,
                                  s.weights[i * nb + static_cast<std::size_t>(j)]});
    }
  }
  return std::clamp(total / static_cast<double>(std::max(na, nb)), 0.0, 1.0);
}

}  // namespace

std::size_t Signature::memory_bytes() const noexcept {
  return sizeof(*this) + maxima.capacity() * sizeof(float) + saddles.capacity() * sizeof(float) +
         (maxima_points.capacity() + saddle_points.capacity()) * sizeof(std::uint32_t);
}

Signature signature(const Descriptor& descriptor) {
  Signature s;
  const std::size_t bands = static_cast<std::size_t>(std::max(0, descriptor.options.bands));
  assert(bands <= 0xffff);
  s.bands = static_cast<std::uint16_t>(bands);
  for (std::size_t i = 0; i < descriptor.points.size(); ++i) {
    const TopoPoint& p = descriptor.points[i];
    if (p.kind == PointKind::maximum) {
      append_point(s.maxima, p, bands);
      s.maxima_points.push_back(static_cast<std::uint32_t>(i));
    } else {
      append_point(s.saddles, p, bands);
      s.saddle_points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return s;
}

ModelMatch model_similarity(const Signature& a, const Signature& b, const MatchOptions& options,
                            bool with_pairs) {
  assert(a.bands == b.bands);
  assert(options.wt >= 0.0 && options.wt <= 1.0 && options.ws >= 0.0 && options.ws <= 1.0);
  thread_local Scratch scratch;
  ModelMatch m;
  std::vector<PointMatch>* pairs = with_pairs ? &m.pairs : nullptr;
  m.maximum_score = point_set_similarity(a.maxima, a.maxima_points, b.maxima, b.maxima_points, a.bands,
                                         options.wt, PointKind::maximum, scratch, pairs);
  m.saddle_score = point_set_similarity(a.saddles, a.saddle_points, b.saddles, b.saddle_points, a.bands,
                                        options.wt, PointKind::saddle, scratch, pairs);
  m.score = std::clamp(options.ws * m.saddle_score + (1.0 - options.ws) * m.maximum_score, 0.0, 1.0);
  return m;
}

}  // namespace topomatch
