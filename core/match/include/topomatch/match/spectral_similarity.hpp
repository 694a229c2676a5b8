// Comparing two models by the spectral method (docs/method.md, "The spectral
// method"): three global terms fused into the ranking score, and the
// topological points matched on their heat kernel signatures to explain it.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/match/model_similarity.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

/// The constants that turn term distances into scores. Each c is the median
/// of its term over the pairs of the training set (TOSCA), tau puts the mean
/// score of two poses of one class at 0.95 there (docs/evaluation.md).
struct SpectralCalibration {
  double spectrum = 0.10549;  ///< c of the log-spectrum term
  double shapedna = 7.8095;   ///< c of the ShapeDNA term
  double hks = 0.16289;       ///< c of the heat-kernel-signature distribution term
  double tau = 3.4443;
  double points = 0.49616;    ///< c of the points term (shown, not ranked)
  double unmatched = 0.30;    ///< the cost of a point left without a partner
  double shape = 22.217;      ///< c of the shape term
};

/// Matching-ready form of a SpectralDescriptor and its Descriptor's points.
struct SpectralSignature {
  std::vector<float> log_spectrum;  ///< ln lambda_1 .. ln lambda_K
  std::vector<float> eigenvalues;   ///< lambda_1 .. lambda_30, for the ShapeDNA term
  std::vector<float> hks;           ///< the log-HKS quantiles
  std::vector<float> maxima;        ///< point signatures of the local maximum points, 9 floats each
  std::vector<float> saddles;       ///< of the saddles
  std::vector<std::uint32_t> maxima_points;  ///< index into Descriptor::points of each maximum
  std::vector<std::uint32_t> saddle_points;  ///< of each saddle
  /// The same three global terms' vectors of the affine-normalised copy
  /// (30 log eigenvalues, the 30 eigenvalues, the HKS quantiles), or empty.
  std::vector<float> affine_log_spectrum;
  std::vector<float> affine_eigenvalues;
  std::vector<float> affine_hks;
  /// The shape term's vector (shape_term_floats: SpectralDescriptor's
  /// shape_harmonics, then its light_field), or empty where it lacks either.
  std::vector<float> shape;

  /// The SpectralDescriptor::format_version it was made from: signatures of
  /// two formats are not compared (storage leaves older ones out until reindex).
  std::uint32_t format_version = SpectralDescriptor::current_format_version;

  bool has_affine() const noexcept { return !affine_log_spectrum.empty(); }

  std::size_t memory_bytes() const noexcept;
};

/// Precondition: `spectral` was made with `topo`'s points (asserted).
SpectralSignature spectral_signature(const SpectralDescriptor& spectral, const Descriptor& topo);

/// The global terms: each distance, and the score S = exp(-D / tau) with
/// D = (d_spectrum / c_spectrum + d_shapedna / c_shapedna + d_hks / c_hks) / 3;
/// per-term scores exp(-(d / c) / tau), so that S is their geometric mean.
struct SpectralScores {
  double score = 0.0;
  double spectrum = 0.0, shapedna = 0.0, hks = 0.0;  ///< per-term scores in (0, 1]
  double distance = 0.0;                             ///< D
  /// The raw term distances d_spectrum, d_shapedna, d_hks (before the
  /// calibration constants) of the canonical copies: what a calibration
  /// takes medians of.
  std::array<double, 3> terms{};
  /// Whether the affine copies gave D (and the per-term scores): D is the
  /// smaller of the two copies' fused distances, where both models have one.
  bool affine = false;
  /// D of each copy (the affine one infinite where either model lacks it).
  double canonical_distance = 0.0, affine_distance = 0.0;
  /// The affine copies' raw term distances (0 where either model lacks one).
  std::array<double, 3> affine_terms{};
};

/// Symmetric; S(a, a) = 1. D = min(D_canonical, D_affine), each the fused
/// distance above over one pair of copies with the same constants, so that
/// a stretched or sheared copy of a model is found by its affine copy.
/// Signatures of different eigenvalue counts are compared over the shorter
/// (an index of one options keeps them equal).
SpectralScores spectral_scores(const SpectralSignature& a, const SpectralSignature& b,
                               const SpectralCalibration& calibration = {});

/// spectral_scores(a, b, calibration).distance, the same bits, without the
/// exponentials: what ranking compares.
double spectral_distance(const SpectralSignature& a, const SpectralSignature& b,
                         const SpectralCalibration& calibration = {});

/// The points of two models matched kind by kind at least total cost (the
/// L2 distance of their signatures); `score` is exp(-(d / c_points) / tau)
/// with d the mean cost per point of the larger set, a point without a
/// partner costing `unmatched`. Pairs index into the two Descriptors' points;
/// `similarity` is exp(-(cost / c_points) / tau).
struct PointsMatch {
  double score = 0.0;
  double distance = 0.0;  ///< d, the mean cost per point of the larger set
  std::vector<PointMatch> pairs;
};
/// How the shape term joins the spectral distance (docs/method.md, "The
/// shape term"). It has no say over pairs the spectrum finds near-isometric,
/// and none for a query whose collection holds near-isometric models of it:
/// how far its `rank`-th nearest entry (beyond copies of it) is, k-th, both
/// in absolute terms and against the median entry, sets the openness
///   u = min(clamp((k-th - tight) / (flat - tight)),
///           clamp((k-th / median - tight_ratio) / (flat_ratio - tight_ratio))),
/// the threshold t = wide + (narrow - wide) u and the weight w u / c_shape,
/// and a pair's ranked distance is
///   D_s + w u clamp((D_s - t) / t, 0, 1) d_shape / c_shape.
/// D_s itself is never lowered, so the models within t keep their spectral
/// order ahead of every other. The absolute pair (tight, flat) and the
/// threshold's range come from the distances of the four dev sets, the
/// ratios and w from the trade-off between shrec11_r500 and psb_train
/// (docs/experiments/shape-term.md).
struct ShapeFusion {
  bool enabled = true;
  std::size_t rank = 7;
  double tight = 0.2, flat = 0.45;
  double tight_ratio = 0.2, flat_ratio = 0.4;
  double wide = 0.5, narrow = 0.2;
  double weight = 5.0;
};

/// One query's gate: the ranked distance is D_s + scale clamp((D_s - threshold)
/// / threshold, 0, 1) d_shape.
struct ShapeGate {
  double threshold = 0.0;
  double scale = 0.0;  ///< w u / c_shape; 0 where the shape term has no say
  double openness = 0.0;  ///< u in [0, 1]: how flat the query's spectral neighbourhood is

  bool open() const noexcept { return scale > 0.0; }
  double operator()(double spectral, double shape) const noexcept {
    if (spectral <= threshold || scale == 0.0) return spectral;
    return spectral + scale * std::min(1.0, (spectral - threshold) / threshold) * shape;
  }
};

/// The gate of a query whose fusion.rank-th nearest entry is at spectral
/// distance `kth`.
ShapeGate shape_gate(double kth, double median, const ShapeFusion& fusion, const SpectralCalibration& calibration);

/// The light field's weight in the shape term: the ratio of the two halves'
/// medians over psb_train's pairs (18.2 and 23.7), so that each counts alike
/// (docs/experiments/shape-term.md, "The light field").
inline constexpr double light_field_weight = 0.77;

/// The shape term's distance: the L1 distance of the two harmonics halves
/// plus light_field_weight times the light_field_distance of the light
/// fields. Vectors of another length are compared by L1 distance; 0 where
/// either is empty or the lengths differ.
double shape_distance(const std::vector<float>& a, const std::vector<float>& b);

/// shape_distance where it is below `bound`; otherwise some value at least
/// `bound` and at most the distance (the harmonics half alone, which spares
/// the light field): what a search for the nearest few needs.
double shape_distance_within(const std::vector<float>& a, const std::vector<float>& b, double bound);

/// The least, over the cube's 24 rotations, of the sum over the views of the
/// L1 distance between a view's moments and those of the view the rotation
/// takes it to (model/light_field.hpp); a and b each point at
/// light_field_floats values.
double light_field_distance(const float* a, const float* b);

PointsMatch spectral_points_match(const SpectralSignature& a, const SpectralSignature& b,
                                  const SpectralCalibration& calibration = {});

}  // namespace topomatch
