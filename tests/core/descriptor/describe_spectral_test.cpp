#include "topomatch/descriptor/describe_spectral.hpp"

#include "topomatch/descriptor/describe.hpp"
#include "topomatch/match/shapedna_similarity.hpp"
#include "topomatch/match/spectral_similarity.hpp"
#include "topomatch/mesh/decimated.hpp"
#include "topomatch/mesh/matrix3.hpp"
#include "topomatch/mesh/mesh.hpp"
#include "topomatch/mesh/transformed.hpp"

#include "generated_meshes.hpp"
#include "test_meshes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace topomatch;

namespace {

Mesh test_creature(int limbs, int species, int pose, std::size_t vertices = 5000) {
  return testing::generated_creature(limbs, species, pose, vertices);
}

struct Described {
  Descriptor topo;
  SpectralDescriptor spectral;
  SpectralSignature signature;
};

Described described(const Mesh& m) {
  auto topo = describe(m, MeshReport{});
  REQUIRE(topo);
  auto spectral = describe_spectral(m, *topo);
  if (!spectral) FAIL(spectral.error().message);
  return {*topo, *spectral, spectral_signature(*spectral, *topo)};
}

}  // namespace

TEST_CASE("describe_spectral: a finite descriptor with a signature per point", "[core][describe_spectral]") {
  const Described d = described(test_creature(4, 0, 1));
  CHECK(d.spectral.eigenvalues.size() == 60);
  CHECK(d.spectral.hks_distribution.size() == hks_distribution_times.size() * hks_quantiles);
  CHECK(d.spectral.point_hks.size() == d.topo.points.size());
  CHECK(d.spectral.coarse_vertices <= 2000);
  CHECK(d.spectral.zero_modes == 1);
  for (std::size_t i = 1; i < d.spectral.eigenvalues.size(); ++i) CHECK(d.spectral.eigenvalues[i] >= d.spectral.eigenvalues[i - 1]);
  CHECK(d.spectral.eigenvalues.front() > 0.0f);
  // Each time's quantiles ascend; the heat spreads, so a later time has a smaller HKS.
  for (std::size_t t = 0; t < hks_distribution_times.size(); ++t)
    for (std::size_t q = 1; q < hks_quantiles; ++q)
      CHECK(d.spectral.hks_distribution[t * hks_quantiles + q] >= d.spectral.hks_distribution[t * hks_quantiles + q - 1]);
  for (const auto& p : d.spectral.point_hks) {
    for (float x : p) CHECK(std::isfinite(x));
    for (std::size_t j = 1; j < p.size(); ++j) CHECK(p[j] <= p[j - 1] + 1e-4f);
  }
  const SpectralScores self = spectral_scores(d.signature, d.signature);
  CHECK(self.score == 1.0);
  CHECK(spectral_points_match(d.signature, d.signature).score == 1.0);
}

TEST_CASE("describe_spectral: the same for a rotated, moved or scaled copy", "[core][describe_spectral]") {
  const Mesh m = test_creature(5, 1, 2);
  Mesh moved = transformed(m, rotation_matrix(2, 1.1));
  moved = transformed(moved, scaling_matrix(0.3, 0.3, 0.3));
  for (const auto v : moved.vertices()) moved.point(v) = moved.point(v) + Vector3(-2, 5, 1);
  const Described a = described(m), b = described(moved);
  REQUIRE(a.spectral.eigenvalues.size() == b.spectral.eigenvalues.size());
  for (std::size_t i = 0; i < a.spectral.eigenvalues.size(); ++i)
    CHECK(b.spectral.eigenvalues[i] == Approx(a.spectral.eigenvalues[i]).epsilon(1e-4));
  const SpectralScores s = spectral_scores(a.signature, b.signature);
  CHECK(s.score > 0.9999);
  CHECK(spectral_points_match(a.signature, b.signature).score > 0.999);
}

TEST_CASE("describe_spectral: two poses of a creature score above two creatures, decimation moves little",
          "[core][describe_spectral]") {
  const Described a = described(test_creature(4, 0, 1)), pose = described(test_creature(4, 0, 9));
  const Described other = described(test_creature(6, 3, 1));
  const double same = spectral_scores(a.signature, pose.signature).score;
  const double different = spectral_scores(a.signature, other.signature).score;
  INFO("two poses " << same << ", two creatures " << different);
  CHECK(same > different);
  const auto fewer = decimated(test_creature(4, 0, 1), 0.5);
  REQUIRE(fewer);
  const double decimated_score = spectral_scores(a.signature, described(*fewer).signature).score;
  INFO("own 50% decimation " << decimated_score);
  // Tessellation noise is the method's floor (docs/evaluation.md measures it on TOSCA).
  CHECK(decimated_score > 0.95);
}

TEST_CASE("describe_spectral: a stretched copy is found by its affine copy", "[core][describe_spectral]") {
  const Mesh m = test_creature(4, 0, 1);
  const Described a = described(m), other = described(test_creature(6, 3, 1));
  CHECK(a.spectral.affine_eigenvalues.size() == affine_eigenpairs);
  CHECK(a.spectral.affine_hks_distribution.size() == hks_distribution_times.size() * hks_quantiles);
  const double another_creature = spectral_scores(a.signature, other.signature).score;
  const SpectralCalibration c;
  for (const auto& stretch : {scaling_matrix(1.5, 0.75, 1.0), scaling_matrix(1.0, 1.5, 0.75)}) {
    const Described stretched = described(transformed(m, stretch));
    const SpectralScores s = spectral_scores(a.signature, stretched.signature);
    const double canonical_only = std::exp(-s.canonical_distance / c.tau);
    INFO("stretched copy " << s.score << ", by the canonical copies alone " << canonical_only << ", another creature "
                           << another_creature);
    // 0.96 against 0.81 and 0.90 by the canonical copies (the affine copies
    // are simplified from differently simplified canonical ones, so not
    // exactly equal); docs/evaluation.md measures it on TOSCA.
    CHECK(s.affine);
    CHECK(s.score > 0.95);
    CHECK(s.score > canonical_only + 0.04);
    CHECK(s.score > another_creature);
  }
  // A rotated copy is still found by its canonical copy, at score 1.
  const Described turned = described(transformed(m, rotation_matrix(0, 0.7)));
  CHECK(spectral_scores(a.signature, turned.signature).score > 0.9999);
}

TEST_CASE("describe_spectral: slivers and needles, a mesh smaller than the copy, refusals", "[core][describe_spectral]") {
  const Mesh bad = topomatch::testing::with_slivers(topomatch::testing::icosphere(3), 30, 0.5, 0.0);
  const Described d = described(bad);
  for (float x : d.spectral.eigenvalues) CHECK(std::isfinite(x));
  for (float x : d.spectral.hks_distribution) CHECK(std::isfinite(x));
  CHECK(d.spectral.coarse_vertices == bad.number_of_vertices());  // under 2000: used whole
  const Mesh m = test_creature(3, 0, 0, 1500);
  auto topo = describe(m, MeshReport{});
  REQUIRE(topo);
  SpectralOptions few;
  few.eigenpairs = 10;
  CHECK(describe_spectral(m, *topo, few).error().code == ErrorCode::bad_parameter);
}

TEST_CASE("describe_shapedna: 30 eigenvalues, a sphere's are 4 pi l(l+1)", "[core][describe_shapedna]") {
  const auto s = describe_shapedna(topomatch::testing::icosphere(4));
  REQUIRE(s);
  REQUIRE(s->eigenvalues.size() == 30);
  for (int i = 0; i < 3; ++i) CHECK(s->eigenvalues[i] == Approx(8 * std::numbers::pi).epsilon(0.01));
  for (int i = 3; i < 8; ++i) CHECK(s->eigenvalues[i] == Approx(24 * std::numbers::pi).epsilon(0.01));
  CHECK(shapedna_similarity(*s, *s) == 1.0);
}
