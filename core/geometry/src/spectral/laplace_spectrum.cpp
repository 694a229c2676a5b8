// Eigen and Spectra stay inside this file: the header speaks std::vector.
#include "topomatch/spectral/laplace_spectrum.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <string>

namespace topomatch {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

double heron(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

/// (A - sigma I)^-1 for Spectra's shift-invert mode, by a sparse LDL'
/// factorization: A is symmetric positive semi-definite, so A - sigma I with
/// sigma < 0 is positive definite.
class ShiftSolve {
public:
  using Scalar = double;
  explicit ShiftSolve(const SparseMatrix& a) : a_(a) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix identity(a_.rows(), a_.cols());
    identity.setIdentity();
    solver_.compute(a_ - sigma * identity);
    if (solver_.info() != Eigen::Success) throw std::runtime_error("the shifted Laplacian is not positive definite");
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, a_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, a_.rows());
    y.noalias() = solver_.solve(x);
  }

private:
  const SparseMatrix& a_;
  Eigen::SimplicialLDLT<SparseMatrix> solver_;
};

/// Connected components of the triangulation (isolated vertices count).
std::size_t component_count(const IntrinsicTriangulation& t) {
  std::vector<std::uint32_t> parent(t.vertex_count);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t components = t.vertex_count;
  for (const auto& f : t.faces) {
    for (int c = 1; c < 3; ++c) {
      const auto a = find(f[0]), b = find(f[c]);
      if (a != b) {
        parent[a] = b;
        --components;
      }
    }
  }
  return components;
}

/// Below this many vertices a dense solve is cheaper and simpler than Lanczos.
constexpr std::size_t dense_below = 400;

}  // namespace

// One function on purpose: assembling the cotangent Laplacian, the shift-invert
// Lanczos solve and the zero-mode bookkeeping share the same matrices and
// sizes, and each stage reads only once; split, they would pass a dozen
// arguments between them.
Expected<LaplaceSpectrum> laplace_spectrum(const CanonicalMesh& mesh, const SpectrumOptions& options) {
  if (options.eigenpairs == 0) return make_error(ErrorCode::bad_parameter, "eigenpairs must be at least 1");
  if (!(options.shift < 0.0)) return make_error(ErrorCode::bad_parameter, "the shift must be negative");
  try {
    LaplaceSpectrum out;
    IntrinsicTriangulation t = intrinsic_triangulation(mesh, options.intrinsic);
    // Unit area exactly (a canonical mesh is close to it; a simplified one less so).
    const double area = t.area();
    if (!(area > 0.0) || !std::isfinite(area))
      return make_error(ErrorCode::descriptor_failed, "the mesh has no area: no Laplace-Beltrami spectrum");
    for (double& l : t.lengths) l /= std::sqrt(area);
    const std::size_t n = t.vertex_count;
    out.vertex_count = n;
    out.flips = t.flips;

    // Cotangent weights and lumped mass on the (mollified, flipped) lengths.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(9 * t.faces.size());
    std::vector<double> diagonal(n, 0.0);
    out.mass.assign(n, 0.0);
    for (std::size_t f = 0; f < t.faces.size(); ++f) {
      const double l0 = t.lengths[3 * f], l1 = t.lengths[3 * f + 1], l2 = t.lengths[3 * f + 2];
      const double face_area = heron(l0, l1, l2);
      if (!(face_area > 0.0)) continue;
      const auto& v = t.faces[f];
      // Halfedge c joins corners c and c + 1; the corner opposite it is c + 2.
      const double len[3] = {l0, l1, l2};
      for (int c = 0; c < 3; ++c) {
        const double a = len[c], b = len[(c + 1) % 3], d = len[(c + 2) % 3];
        const double weight = 0.5 * (b * b + d * d - a * a) / (4.0 * face_area);
        const std::uint32_t i = v[c], j = v[(c + 1) % 3];
        entries.emplace_back(i, j, -weight);
        entries.emplace_back(j, i, -weight);
        diagonal[i] += weight;
        diagonal[j] += weight;
      }
      for (int c = 0; c < 3; ++c) out.mass[v[c]] += face_area / 3.0;
    }
    const double total_mass = std::accumulate(out.mass.begin(), out.mass.end(), 0.0);
    if (!(total_mass > 0.0)) return make_error(ErrorCode::descriptor_failed, "every face is degenerate");
    // A vertex on no face of positive area gets a sliver of mass: it is a
    // zero mode of its own, counted with the components, not a division by zero.
    const double floor = 1e-12 * total_mass / static_cast<double>(n);
    for (double& m : out.mass) m = std::max(m, floor);
    for (std::size_t i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal[i]);

    // A = M^-1/2 L M^-1/2: symmetric, with the same eigenvalues as L x = lambda M x.
    std::vector<double> inv_sqrt_mass(n);
    for (std::size_t i = 0; i < n; ++i) inv_sqrt_mass[i] = 1.0 / std::sqrt(out.mass[i]);
    for (auto& e : entries)
      e = Eigen::Triplet<double>(e.row(), e.col(), e.value() * inv_sqrt_mass[e.row()] * inv_sqrt_mass[e.col()]);
    SparseMatrix a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    a.setFromTriplets(entries.begin(), entries.end());

    out.zero_modes = std::min(component_count(t), n);
    const std::size_t wanted = std::min(options.eigenpairs, n - out.zero_modes);
    const std::size_t nev = wanted + out.zero_modes;
    if (wanted == 0) return make_error(ErrorCode::descriptor_failed, "the mesh is too small for any eigenpair");

    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
    if (n < dense_below || nev + 2 >= n) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(Eigen::MatrixXd(a), options.vectors ? Eigen::ComputeEigenvectors
                                                                                                 : Eigen::EigenvaluesOnly);
      if (dense.info() != Eigen::Success) return make_error(ErrorCode::descriptor_failed, "the dense eigensolver failed");
      values = dense.eigenvalues().head(static_cast<Eigen::Index>(nev));
      if (options.vectors) vectors = dense.eigenvectors().leftCols(static_cast<Eigen::Index>(nev));
    } else {
      ShiftSolve op(a);
      const auto ncv = static_cast<Eigen::Index>(std::min(n, std::max(2 * nev + 1, nev + 20)));
      Spectra::SymEigsShiftSolver<ShiftSolve> eigs(op, static_cast<Eigen::Index>(nev), ncv, options.shift);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
      if (eigs.info() != Spectra::CompInfo::Successful)
        return make_error(ErrorCode::descriptor_failed, "the eigensolver did not converge");
      values = eigs.eigenvalues();
      if (options.vectors) vectors = eigs.eigenvectors();
    }
    // The zero modes come first (eigenvalues in ascending order).
    out.values.reserve(nev);
    for (std::size_t i = 0; i < nev; ++i)
      out.values.push_back(i < out.zero_modes ? 0.0 : std::max(0.0, values[static_cast<Eigen::Index>(i)]));
    if (options.vectors) {
      out.vectors.resize(n * nev);
      for (std::size_t i = 0; i < nev; ++i)
        for (std::size_t v = 0; v < n; ++v)
          out.vectors[i * n + v] = vectors(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(i)) * inv_sqrt_mass[v];
    }
    for (const double x : out.values)
      if (!std::isfinite(x)) return make_error(ErrorCode::descriptor_failed, "the spectrum is not finite");
    for (const double x : out.vectors)
      if (!std::isfinite(x)) return make_error(ErrorCode::descriptor_failed, "an eigenvector is not finite");
    return out;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("Laplace-Beltrami eigenpairs failed: ") + e.what());
  }
}

}  // namespace topomatch
