// Plain value types of the spectral descriptors: topomatch's default method
// (the Laplace-Beltrami spectrum, the distribution of the heat kernel
// signature and a heat kernel signature per topological point) and the
// ShapeDNA baseline (Reuter et al. 2006). docs/method.md gives the formulas.
#pragma once

#include "topomatch/model/light_field.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

/// Heat kernel signature times on the unit-area surface (the middle of
/// 12 log-spaced times from 0.005 to 2; docs/method.md says why).
inline constexpr std::array<double, 3> hks_distribution_times{0.0441747, 0.07615958, 0.1313032};
/// Quantile levels (j + 1/2) / 16 of each time's distribution.
inline constexpr std::size_t hks_quantiles = 16;
/// A point's signature: the log heat kernel signature at these times (the
/// upper 9 of the same 12), averaged over a geodesic ball around the point.
inline constexpr std::array<double, 9> point_hks_times{0.02562257, 0.0441747, 0.07615958, 0.1313032, 0.2263739,
                                                      0.3902809,  0.6728654, 1.160056,   2.0};

/// The affine-normalised copy (docs/method.md, "The affine copy"): the
/// canonical copy whitened by its volume's second moments and simplified to
/// about this many vertices, with this many non-zero eigenpairs.
inline constexpr std::uint32_t affine_vertices = 600;
inline constexpr std::uint32_t affine_eigenpairs = 30;

/// The lengths of the three global terms' vectors as the default options
/// make them (SpectralSignature, match/spectral_similarity.hpp): the
/// log-spectrum term compares `default_eigenpairs` values, the ShapeDNA term
/// the first `shapedna_term_eigenvalues` eigenvalues, the HKS term
/// `hks_distribution_floats` quantiles; the affine copy's the same with
/// affine_eigenpairs. Fixed-width layouts (the prefilter's vectors) use these.
inline constexpr std::uint32_t default_eigenpairs = 60;
inline constexpr std::size_t shapedna_term_eigenvalues = 30;
inline constexpr std::size_t hks_distribution_floats = hks_distribution_times.size() * hks_quantiles;
static_assert(affine_eigenpairs >= shapedna_term_eigenvalues);

/// The shape term's layout (shape_harmonics, descriptor/shape_harmonics.hpp):
/// a grid of shape_grid cells a side spanning shape_extent_rms times the
/// surface's RMS radius each way from its centroid, shape_shells spheres,
/// the degrees below shape_bands, a Gaussian of shape_sigma_voxels cells
/// (chosen on psb_train, docs/experiments/shape-term.md).
inline constexpr std::size_t shape_grid = 64;
inline constexpr double shape_extent_rms = 2.5;
inline constexpr std::size_t shape_shells = 16;
inline constexpr std::size_t shape_bands = 16;
inline constexpr double shape_sigma_voxels = 4.0;
inline constexpr std::size_t shape_harmonic_floats = shape_shells * shape_bands;
/// The shape term's vector in a SpectralSignature: the harmonic energies, then
/// the light field (model/light_field.hpp).
inline constexpr std::size_t shape_term_floats = shape_harmonic_floats + light_field_floats;

struct SpectralOptions {
  /// Vertices of the simplified copy the eigenpairs are computed on (a
  /// mesh with fewer is used whole).
  std::uint32_t coarse_vertices = 2000;
  /// Non-zero eigenvalues kept: the log-spectrum term compares all of them,
  /// the ShapeDNA term the first 30.
  std::uint32_t eigenpairs = default_eigenpairs;
  /// Radius of a point's ball, as a fraction of sqrt(area).
  double point_radius = 0.1;

  bool operator==(const SpectralOptions&) const = default;
};

struct SpectralDescriptor {
  /// Bumped whenever the numbers would come out differently for the same
  /// mesh and options; storage reindexes older ones.
  static constexpr std::uint32_t current_format_version = 5;

  std::uint32_t format_version = current_format_version;
  SpectralOptions options;
  /// lambda_1 .. lambda_eigenpairs of the unit-area simplified copy, ascending (zero modes left out).
  std::vector<float> eigenvalues;
  /// For each of hks_distribution_times, the hks_quantiles area-weighted
  /// quantiles of log HKS over the surface.
  std::vector<float> hks_distribution;
  /// Per topological point (in Descriptor::points order): log HKS at
  /// point_hks_times averaged over the point's ball.
  std::vector<std::array<float, point_hks_times.size()>> point_hks;
  std::uint32_t coarse_vertices = 0;  ///< vertices of the copy the eigenpairs were computed on
  std::uint32_t zero_modes = 0;       ///< its connected components
  /// The same spectrum (affine_eigenpairs values) and HKS distribution of
  /// the affine-normalised copy; both empty where the copy encloses no volume
  /// to whiten by, or is too small (format 2 on; format 1 never has them).
  std::vector<float> affine_eigenvalues;
  std::vector<float> affine_hks_distribution;
  /// The shape term: shape_harmonic_floats spherical harmonic energies of
  /// the surface's distance field (format 4 on; empty before).
  std::vector<float> shape_harmonics;
  /// Its second view: light_field_floats Zernike moment magnitudes of the
  /// silhouettes (descriptor/light_field.hpp; format 5 on, empty before).
  std::vector<float> light_field;
};

/// Reuter's ShapeDNA: the first 30 non-zero eigenvalues of the cotangent
/// Laplacian with lumped mass on the whole unit-area mesh.
struct ShapeDnaDescriptor {
  static constexpr std::uint32_t current_format_version = 2;
  static constexpr std::size_t eigenvalue_count = shapedna_term_eigenvalues;

  std::uint32_t format_version = current_format_version;
  std::vector<float> eigenvalues;  ///< ascending, at most eigenvalue_count
};

}  // namespace topomatch
