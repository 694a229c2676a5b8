#include "topomatch/match/spectral_similarity.hpp"

#include "topomatch/match/assignment.hpp"
#include "topomatch/match/shapedna_similarity.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

namespace topomatch {
namespace {

constexpr std::size_t point_floats = point_hks_times.size();

/// The sum of |a_i - b_i| over the first n values.
double abs_difference_sum(const std::vector<float>& a, const std::vector<float>& b, std::size_t n) {
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += std::fabs(static_cast<double>(a[i]) - b[i]);
  return sum;
}

/// For each of the cube's 24 rotations (the signed permutation matrices of
/// determinant 1), the view each light-field view goes to.
struct ViewRotations {
  std::vector<std::array<std::uint8_t, light_field_views>> to;
  ViewRotations() {
    const auto& d = light_field_directions();
    constexpr std::array<std::array<std::size_t, 3>, 6> orders{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    for (const auto& order : orders)
      for (int signs = 0; signs < 8; ++signs) {
        // Row r of the matrix has sign[r] in column order[r].
        const std::array<double, 3> sign{signs & 1 ? -1.0 : 1.0, signs & 2 ? -1.0 : 1.0, signs & 4 ? -1.0 : 1.0};
        const bool odd_order = ((order[0] > order[1]) + (order[0] > order[2]) + (order[1] > order[2])) % 2 == 1;
        if ((sign[0] * sign[1] * sign[2] < 0.0) != odd_order) continue;  // determinant -1
        std::array<std::uint8_t, light_field_views> image{};
        for (std::size_t i = 0; i < light_field_views; ++i) {
          const Direction r{sign[0] * d[i][order[0]], sign[1] * d[i][order[1]], sign[2] * d[i][order[2]]};
          for (std::size_t j = 0; j < light_field_views; ++j)
            if (std::fabs(r[0] * d[j][0] + r[1] * d[j][1] + r[2] * d[j][2]) > 0.999) image[i] = static_cast<std::uint8_t>(j);
        }
        to.push_back(image);
      }
    assert(to.size() == 24);
  }
};

/// The view groups each rotation keeps to itself: axes, cube diagonals, face diagonals.
constexpr std::array<std::size_t, 4> view_groups{0, 3, 7, light_field_views};

/// The same over n floats, n a multiple of 4, in four lanes that the
/// compiler can keep in one vector register (a reduction in one float it
/// may not reorder).
float abs_difference_sum4(const float* a, const float* b, std::size_t n) {
  std::array<float, 4> lanes{};
  for (std::size_t i = 0; i < n; i += 4)
    for (std::size_t l = 0; l < 4; ++l) lanes[l] += std::fabs(a[i + l] - b[i + l]);
  return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
}

double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0.0;
  return abs_difference_sum(a, b, n) / static_cast<double>(n);
}

double l2(const float* a, const float* b) {
  double sum = 0.0;
  for (std::size_t j = 0; j < point_floats; ++j) {
    const double d = static_cast<double>(a[j]) - b[j];
    sum += d * d;
  }
  return std::sqrt(sum);
}

}  // namespace

std::size_t SpectralSignature::memory_bytes() const noexcept {
  return sizeof(*this) +
         (log_spectrum.capacity() + eigenvalues.capacity() + hks.capacity() + maxima.capacity() + saddles.capacity() +
          affine_log_spectrum.capacity() + affine_eigenvalues.capacity() + affine_hks.capacity() + shape.capacity()) *
             sizeof(float) +
         (maxima_points.capacity() + saddle_points.capacity()) * sizeof(std::uint32_t);
}

SpectralSignature spectral_signature(const SpectralDescriptor& spectral, const Descriptor& topo) {
  assert(spectral.point_hks.size() == topo.points.size());
  SpectralSignature s;
  s.format_version = spectral.format_version;
  for (const float lambda : spectral.eigenvalues) s.log_spectrum.push_back(std::log(lambda));
  const std::size_t sdna = std::min<std::size_t>(shapedna_term_eigenvalues, spectral.eigenvalues.size());
  s.eigenvalues.assign(spectral.eigenvalues.begin(), spectral.eigenvalues.begin() + static_cast<std::ptrdiff_t>(sdna));
  s.hks = spectral.hks_distribution;
  if (!spectral.affine_eigenvalues.empty() && !spectral.affine_hks_distribution.empty()) {
    for (const float lambda : spectral.affine_eigenvalues) s.affine_log_spectrum.push_back(std::log(lambda));
    const std::size_t n = std::min<std::size_t>(shapedna_term_eigenvalues, spectral.affine_eigenvalues.size());
    s.affine_eigenvalues.assign(spectral.affine_eigenvalues.begin(),
                                spectral.affine_eigenvalues.begin() + static_cast<std::ptrdiff_t>(n));
    s.affine_hks = spectral.affine_hks_distribution;
  }
  if (spectral.shape_harmonics.size() == shape_harmonic_floats && spectral.light_field.size() == light_field_floats) {
    s.shape = spectral.shape_harmonics;
    s.shape.insert(s.shape.end(), spectral.light_field.begin(), spectral.light_field.end());
  }
  const std::size_t n = std::min(spectral.point_hks.size(), topo.points.size());
  for (std::size_t i = 0; i < n; ++i) {
    const bool maximum = topo.points[i].kind == PointKind::maximum;
    auto& floats = maximum ? s.maxima : s.saddles;
    floats.insert(floats.end(), spectral.point_hks[i].begin(), spectral.point_hks[i].end());
    (maximum ? s.maxima_points : s.saddle_points).push_back(static_cast<std::uint32_t>(i));
  }
  return s;
}

namespace {

/// One copy's three vectors (the canonical or the affine one).
struct Copy {
  const std::vector<float>& log_spectrum;
  const std::vector<float>& eigenvalues;
  const std::vector<float>& hks;
};
Copy canonical_of(const SpectralSignature& s) { return {s.log_spectrum, s.eigenvalues, s.hks}; }
Copy affine_of(const SpectralSignature& s) { return {s.affine_log_spectrum, s.affine_eigenvalues, s.affine_hks}; }

/// The raw term distances of two copies: spectrum, ShapeDNA, HKS.
std::array<double, 3> raw_terms(const Copy& a, const Copy& b) {
  return {mean_abs_difference(a.log_spectrum, b.log_spectrum), shapedna_distance(a.eigenvalues, b.eigenvalues),
          mean_abs_difference(a.hks, b.hks)};
}

double fused(const std::array<double, 3>& terms, const SpectralCalibration& c) {
  return (terms[0] / c.spectrum + terms[1] / c.shapedna + terms[2] / c.hks) / 3.0;
}

}  // namespace

double spectral_distance(const SpectralSignature& a, const SpectralSignature& b, const SpectralCalibration& c) {
  const double canonical = fused(raw_terms(canonical_of(a), canonical_of(b)), c);
  if (!a.has_affine() || !b.has_affine()) return canonical;
  // Most pairs are nearer in the canonical frame: the affine terms are
  // added one at a time and given up once they reach it. Each partial sum
  // is built in fused()'s order from the same quotients, so it is at most
  // the full sum in floating point too, and the minimum comes out the same
  // bits as spectral_scores'.
  const double hks = mean_abs_difference(a.affine_hks, b.affine_hks) / c.hks;
  if (hks / 3.0 >= canonical) return canonical;
  const double spectrum = mean_abs_difference(a.affine_log_spectrum, b.affine_log_spectrum) / c.spectrum;
  if ((spectrum + hks) / 3.0 >= canonical) return canonical;
  const double shapedna = shapedna_distance(a.affine_eigenvalues, b.affine_eigenvalues) / c.shapedna;
  return std::min(canonical, (spectrum + shapedna + hks) / 3.0);
}

SpectralScores spectral_scores(const SpectralSignature& a, const SpectralSignature& b,
                               const SpectralCalibration& c) {
  SpectralScores out;
  out.terms = raw_terms(canonical_of(a), canonical_of(b));
  out.canonical_distance = fused(out.terms, c);
  out.affine_distance = std::numeric_limits<double>::infinity();
  std::array<double, 3> shown = out.terms;
  if (a.has_affine() && b.has_affine()) {
    const auto affine = raw_terms(affine_of(a), affine_of(b));
    out.affine_terms = affine;
    out.affine_distance = fused(affine, c);
    if (out.affine_distance < out.canonical_distance) {
      out.affine = true;
      shown = affine;
    }
  }
  out.distance = std::min(out.canonical_distance, out.affine_distance);
  out.score = std::exp(-out.distance / c.tau);
  out.spectrum = std::exp(-(shown[0] / c.spectrum) / c.tau);
  out.shapedna = std::exp(-(shown[1] / c.shapedna) / c.tau);
  out.hks = std::exp(-(shown[2] / c.hks) / c.tau);
  return out;
}

ShapeGate shape_gate(double kth, double median, const ShapeFusion& fusion, const SpectralCalibration& calibration) {
  if (!fusion.enabled || !(fusion.flat > fusion.tight) || !(fusion.flat_ratio > fusion.tight_ratio) || !(median > 0.0))
    return {};
  const double u = std::min(std::clamp((kth - fusion.tight) / (fusion.flat - fusion.tight), 0.0, 1.0),
                            std::clamp((kth / median - fusion.tight_ratio) / (fusion.flat_ratio - fusion.tight_ratio), 0.0, 1.0));
  return {fusion.wide + (fusion.narrow - fusion.wide) * u, fusion.weight * u / calibration.shape, u};
}

double shape_distance(const std::vector<float>& a, const std::vector<float>& b) {
  return shape_distance_within(a, b, std::numeric_limits<double>::infinity());
}

double shape_distance_within(const std::vector<float>& a, const std::vector<float>& b, double bound) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 0.0;
  if (a.size() != shape_term_floats) return abs_difference_sum(a, b, a.size());
  static_assert(shape_harmonic_floats % 4 == 0 && light_field_moments % 4 == 0);
  const double harmonics = abs_difference_sum4(a.data(), b.data(), shape_harmonic_floats);
  if (harmonics >= bound) return harmonics;
  return harmonics +
         light_field_weight * light_field_distance(a.data() + shape_harmonic_floats, b.data() + shape_harmonic_floats);
}

double light_field_distance(const float* a, const float* b) {
  static const ViewRotations rotations;
  constexpr std::size_t views = light_field_views, moments = light_field_moments;
  // Only views of one group can be taken to each other: 9 + 16 + 36 pairs.
  std::array<float, views * views> cost{};
  for (std::size_t g = 0; g + 1 < view_groups.size(); ++g)
    for (std::size_t i = view_groups[g]; i < view_groups[g + 1]; ++i)
      for (std::size_t j = view_groups[g]; j < view_groups[g + 1]; ++j) {
        cost[i * views + j] = abs_difference_sum4(a + i * moments, b + j * moments, moments);
      }
  float best = std::numeric_limits<float>::infinity();
  for (const auto& to : rotations.to) {
    float sum = 0.0f;
    for (std::size_t i = 0; i < views; ++i) sum += cost[i * views + to[i]];
    best = std::min(best, sum);
  }
  return best;
}

PointsMatch spectral_points_match(const SpectralSignature& a, const SpectralSignature& b,
                                  const SpectralCalibration& c) {
  PointsMatch out;
  double cost = 0.0;
  std::size_t larger = 0;
  std::vector<double> weights;
  for (const PointKind kind : {PointKind::maximum, PointKind::saddle}) {
    const bool maximum = kind == PointKind::maximum;
    const auto& fa = maximum ? a.maxima : a.saddles;
    const auto& fb = maximum ? b.maxima : b.saddles;
    const auto& ia = maximum ? a.maxima_points : a.saddle_points;
    const auto& ib = maximum ? b.maxima_points : b.saddle_points;
    const std::size_t na = ia.size(), nb = ib.size();
    larger += std::max(na, nb);
    cost += c.unmatched * static_cast<double>(std::max(na, nb) - std::min(na, nb));
    if (na == 0 || nb == 0) continue;
    // Least total cost is the greatest total of negated costs.
    weights.assign(na * nb, 0.0);
    for (std::size_t i = 0; i < na; ++i)
      for (std::size_t j = 0; j < nb; ++j) weights[i * nb + j] = -l2(&fa[i * point_floats], &fb[j * point_floats]);
    const Assignment assignment = max_weight_assignment(weights, na, nb);
    for (std::size_t i = 0; i < na; ++i) {
      const std::int32_t j = assignment.row_to_column[i];
      if (j < 0) continue;
      const double pair_cost = -weights[i * nb + static_cast<std::size_t>(j)];
      cost += pair_cost;
      out.pairs.push_back({ia[i], ib[static_cast<std::size_t>(j)], kind, std::exp(-(pair_cost / c.points) / c.tau)});
    }
  }
  const double d = larger > 0 ? cost / static_cast<double>(larger) : 0.0;
  out.distance = d;
  out.score = std::exp(-(d / c.points) / c.tau);
  return out;
}

}  // namespace topomatch
