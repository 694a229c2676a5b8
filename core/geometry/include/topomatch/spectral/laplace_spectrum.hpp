// The low end of the Laplace-Beltrami spectrum of a surface: the cotangent
// Laplacian L with lumped (barycentric) mass M, L x = lambda M x, on the mesh
// scaled to unit area, so that eigenvalues do not depend on the mesh's size.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/spectral/canonical_mesh.hpp"
#include "topomatch/spectral/intrinsic_triangulation.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace topomatch {

struct SpectrumOptions {
  std::size_t eigenpairs = 60;  ///< non-zero eigenpairs wanted (fewer on a mesh too small for them)
  IntrinsicOptions intrinsic;   ///< mollification and intrinsic Delaunay flips
  /// The shift-invert shift, on the unit-area mesh: slightly negative, since
  /// L - sigma M must be positive definite (sigma = 0 is singular: constants
  /// are in the null space of L).
  double shift = -0.01;
  bool vectors = true;          ///< also return the eigenvectors
};

struct LaplaceSpectrum {
  /// Ascending. The first zero_modes are the zero eigenvalues (set to 0),
  /// then the non-zero ones asked for.
  std::vector<double> values;
  /// Column-major, vertex_count x values.size(), mass-orthonormal on the
  /// unit-area mesh (x_i' M x_j = delta_ij); a zero mode is constant on its
  /// component. Empty unless options.vectors.
  std::vector<double> vectors;
  std::vector<double> mass;     ///< lumped vertex areas of the unit-area mesh (sum 1)
  std::size_t vertex_count = 0;
  std::size_t zero_modes = 0;   ///< one per connected component
  std::size_t flips = 0;        ///< intrinsic Delaunay flips made

  /// The non-zero eigenvalues.
  std::span<const double> nonzero() const { return std::span(values).subspan(zero_modes); }
  /// Eigenvector i (counting the zero modes) at vertex v.
  double vector(std::size_t i, std::size_t v) const { return vectors[i * vertex_count + v]; }
};

/// The zero modes and the first options.eigenpairs non-zero eigenpairs of
/// `mesh` (its lengths made unit-area), by shift-invert Lanczos (Spectra) on
/// M^-1/2 L M^-1/2 with a sparse Cholesky factorization (Eigen), or a dense
/// solve on a mesh of a few hundred vertices. Every number returned is
/// finite. Errors: descriptor_failed (no face of positive area, the solver
/// did not converge), bad_parameter (eigenpairs 0, shift not negative).
Expected<LaplaceSpectrum> laplace_spectrum(const CanonicalMesh& mesh, const SpectrumOptions& options = {});

}  // namespace topomatch
