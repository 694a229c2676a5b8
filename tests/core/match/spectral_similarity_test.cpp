#include "topomatch/match/spectral_similarity.hpp"

#include "topomatch/match/shapedna_similarity.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace topomatch;

namespace {

/// A signature with `maxima` and `saddles` points and values from `seed`.
SpectralSignature synthetic(unsigned seed, std::size_t maxima, std::size_t saddles) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  SpectralSignature s;
  for (int i = 1; i <= 60; ++i) {
    const float lambda = 10.0f * static_cast<float>(i) * (1.0f + 0.05f * u(rng));
    s.log_spectrum.push_back(std::log(lambda));
    if (i <= 30) s.eigenvalues.push_back(lambda);
  }
  for (int i = 0; i < 48; ++i) s.hks.push_back(u(rng));
  std::uint32_t index = 0;
  for (std::size_t i = 0; i < maxima; ++i, ++index) {
    for (int j = 0; j < 9; ++j) s.maxima.push_back(u(rng));
    s.maxima_points.push_back(index);
  }
  for (std::size_t i = 0; i < saddles; ++i, ++index) {
    for (int j = 0; j < 9; ++j) s.saddles.push_back(u(rng));
    s.saddle_points.push_back(index);
  }
  return s;
}

}  // namespace

TEST_CASE("spectral_scores: symmetric, 1 on itself, the geometric mean of its terms", "[core][spectral_similarity]") {
  const auto a = synthetic(1, 5, 3), b = synthetic(2, 6, 2);
  const auto ab = spectral_scores(a, b), ba = spectral_scores(b, a);
  CHECK(ab.score == ba.score);
  CHECK(spectral_scores(a, a).score == 1.0);
  CHECK(ab.score < 1.0);
  CHECK(ab.score > 0.0);
  CHECK(ab.score == Approx(std::cbrt(ab.spectrum * ab.shapedna * ab.hks)).epsilon(1e-12));
  // The ShapeDNA term is Reuter's distance over the calibration constant.
  const SpectralCalibration c;
  const double d = shapedna_distance(a.eigenvalues, b.eigenvalues);
  CHECK(ab.shapedna == Approx(std::exp(-(d / c.shapedna) / c.tau)).epsilon(1e-12));
  // Closer spectra score higher.
  auto near = a;
  for (float& x : near.log_spectrum) x += 0.01f;
  auto far = a;
  for (float& x : far.log_spectrum) x += 0.1f;
  CHECK(spectral_scores(a, near).spectrum > spectral_scores(a, far).spectrum);
}

TEST_CASE("spectral_points_match: kinds kept apart, unmatched points cost, pairs index the descriptors",
          "[core][spectral_similarity]") {
  const auto a = synthetic(3, 5, 3);
  const auto self = spectral_points_match(a, a);
  CHECK(self.score == 1.0);
  REQUIRE(self.pairs.size() == 8);
  for (const auto& p : self.pairs) {
    CHECK(p.a == p.b);
    CHECK(p.similarity == 1.0);
  }
  // Dropping a saddle leaves it unmatched: a lower score, one pair fewer, no cross-kind pair.
  auto fewer = a;
  fewer.saddles.resize(fewer.saddles.size() - 9);
  fewer.saddle_points.pop_back();
  const auto m = spectral_points_match(a, fewer);
  CHECK(m.pairs.size() == 7);
  CHECK(m.score < 1.0);
  for (const auto& p : m.pairs) {
    const bool a_max = std::find(a.maxima_points.begin(), a.maxima_points.end(), p.a) != a.maxima_points.end();
    CHECK(a_max == (p.kind == PointKind::maximum));
  }
  // No points on either side: nothing to explain, a perfect points score.
  SpectralSignature none = synthetic(4, 0, 0);
  CHECK(spectral_points_match(none, none).score == 1.0);
  CHECK(spectral_points_match(none, none).pairs.empty());
  CHECK(spectral_points_match(a, none).score < 1.0);
}

TEST_CASE("spectral distance with affine copies: the smaller copy's, the same bits as spectral_scores",
          "[core][spectral_similarity]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const auto with_affine = [&](SpectralSignature s, float spread) {
    for (int i = 1; i <= 30; ++i) {
      const float lambda = 12.0f * static_cast<float>(i) * (1.0f + spread * u(rng));
      s.affine_log_spectrum.push_back(std::log(lambda));
      s.affine_eigenvalues.push_back(lambda);
    }
    for (int i = 0; i < 48; ++i) s.affine_hks.push_back(spread * u(rng));
    return s;
  };
  const SpectralCalibration c;
  int affine_won = 0, canonical_won = 0;
  for (unsigned seed = 0; seed < 200; ++seed) {
    // Affine spreads from much nearer to much farther than the canonical
    // terms (whose HKS quantiles are uniform in [-1, 1]).
    const float spread = 0.05f + 0.1f * static_cast<float>(seed % 20);
    const SpectralSignature a = with_affine(synthetic(seed, 2, 1), spread);
    const SpectralSignature b = with_affine(synthetic(seed + 1000, 3, 2), spread);
    const SpectralScores s = spectral_scores(a, b, c);
    CHECK(spectral_distance(a, b, c) == s.distance);
    CHECK(s.distance == std::min(s.canonical_distance, s.affine_distance));
    CHECK(s.affine == (s.affine_distance < s.canonical_distance));
    CHECK(spectral_distance(b, a, c) == s.distance);
    (s.affine ? affine_won : canonical_won) += 1;
    // The per-term scores are the winning copy's: their geometric mean is S.
    CHECK(std::cbrt(s.spectrum * s.shapedna * s.hks) == Approx(s.score).epsilon(1e-9));
    // Without an affine copy on either side, the canonical copies alone.
    SpectralSignature plain = b;
    plain.affine_log_spectrum.clear();
    plain.affine_eigenvalues.clear();
    plain.affine_hks.clear();
    CHECK(spectral_distance(a, plain, c) == s.canonical_distance);
    CHECK_FALSE(spectral_scores(a, plain, c).affine);
  }
  INFO("affine " << affine_won << ", canonical " << canonical_won);
  CHECK(affine_won > 20);
  CHECK(canonical_won > 20);
}
