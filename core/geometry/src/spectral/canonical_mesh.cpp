#include "topomatch/spectral/canonical_mesh.hpp"

#include "topomatch/mesh/mesh.hpp"

#include "simplified_triangles.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <exception>
#include <string>

namespace topomatch {
namespace {

/// `triangles` over `positions` (3 floats per vertex, n vertices) simplified
/// towards `max_vertices` (simplified_triangles), with the kept vertices'
/// positions and sources.
CanonicalMesh simplified_copy(const std::vector<std::array<std::uint32_t, 3>>& triangles,
                              const std::vector<float>& positions, std::size_t n, std::size_t max_vertices) {
  std::vector<unsigned int> indices;
  indices.reserve(3 * triangles.size());
  for (const auto& t : triangles) indices.insert(indices.end(), t.begin(), t.end());
  SimplifiedTriangles kept = simplified_triangles(std::move(indices), positions, n, max_vertices);
  CanonicalMesh out;
  out.triangles = std::move(kept.triangles);
  out.positions.reserve(kept.source.size());
  for (const std::uint32_t v : kept.source) out.positions.push_back({positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]});
  out.source = std::move(kept.source);
  return out;
}

}  // namespace

Expected<CanonicalMesh> canonical_mesh(const Mesh& mesh, std::size_t max_vertices) {
  try {
    const std::size_t n = mesh.number_of_vertices();
    std::vector<std::array<double, 3>> p(n);
    for (const auto v : mesh.vertices()) {
      const Point3& q = mesh.point(v);
      p[v.idx()] = {q.x(), q.y(), q.z()};
    }
    std::vector<std::array<std::uint32_t, 3>> triangles;
    triangles.reserve(mesh.number_of_faces());
    for (const auto f : mesh.faces()) {
      const auto h = mesh.halfedge(f);
      triangles.push_back({static_cast<std::uint32_t>(mesh.source(h).idx()), static_cast<std::uint32_t>(mesh.target(h).idx()),
                           static_cast<std::uint32_t>(mesh.target(mesh.next(h)).idx())});
    }

    // Lumped vertex areas, then the area-weighted centroid and covariance.
    std::vector<double> mass(n, 0.0);
    double area = 0.0;
    for (const auto& t : triangles) {
      const Eigen::Vector3d a(p[t[0]].data()), b(p[t[1]].data()), c(p[t[2]].data());
      const double at = 0.5 * (b - a).cross(c - a).norm();
      area += at;
      for (const auto v : t) mass[v] += at / 3.0;
    }
    if (!(area > 0.0) || !std::isfinite(area))
      return make_error(ErrorCode::descriptor_failed, "the mesh has no area: no canonical frame");
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (std::size_t v = 0; v < n; ++v) centre += mass[v] * Eigen::Vector3d(p[v].data());
    centre /= area;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t v = 0; v < n; ++v) {
      const Eigen::Vector3d x = Eigen::Vector3d(p[v].data()) - centre;
      covariance += mass[v] * x * x.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance / area);
    // Columns in order of decreasing variance (the solver sorts increasing).
    Eigen::Matrix3d axes;
    for (int k = 0; k < 3; ++k) axes.col(k) = eig.eigenvectors().col(2 - k);
    Eigen::Vector3d third = Eigen::Vector3d::Zero();
    for (std::size_t v = 0; v < n; ++v) {
      const Eigen::Vector3d y = axes.transpose() * (Eigen::Vector3d(p[v].data()) - centre);
      third += mass[v] * y.cwiseProduct(y).cwiseProduct(y);
    }
    for (int k = 0; k < 3; ++k)
      if (third[k] < 0.0) axes.col(k) = -axes.col(k);
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);

    const double scale = 1.0 / std::sqrt(area);
    // The simplifier sees floats; the frame's positions are rounded to float
    // for everyone, so that rounding noise of a rotated input stays below them.
    std::vector<float> canonical(3 * n);
    for (std::size_t v = 0; v < n; ++v) {
      const Eigen::Vector3d y = scale * (axes.transpose() * (Eigen::Vector3d(p[v].data()) - centre));
      for (int k = 0; k < 3; ++k) canonical[3 * v + k] = static_cast<float>(y[k]);
    }

    CanonicalMesh out = simplified_copy(triangles, canonical, n, max_vertices);
    out.scale = scale;
    if (out.triangles.empty()) return make_error(ErrorCode::descriptor_failed, "simplification left no face");
    return out;
  } catch (const std::exception& e) {
    return make_error(ErrorCode::descriptor_failed, std::string("canonical mesh failed: ") + e.what());
  }
}

std::optional<CanonicalMesh> affine_normalised(const CanonicalMesh& canonical, std::size_t max_vertices) {
  // Signed tetrahedra (origin, a, b, c): for a closed surface their volumes,
  // first and second moments sum to the enclosed solid's, wherever the
  // origin is (for an open one they depend on it).
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : canonical.triangles) {
    const Eigen::Vector3d a(canonical.positions[t[0]].data()), b(canonical.positions[t[1]].data()),
        c(canonical.positions[t[2]].data());
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (volume < 0.0) {  // faces oriented inwards
    volume = -volume;
    first = -first;
    second = -second;
  }
  // The canonical copy has unit area: a unit-area sphere encloses 0.094.
  constexpr double least_volume = 1e-3;
  constexpr double most_anisotropy = 1e4;  // of the moments' eigenvalues: 100:1 in length
  if (!(volume >= least_volume) || !std::isfinite(volume)) return std::nullopt;
  const Eigen::Vector3d centre = first / volume;
  const Eigen::Matrix3d covariance = second / volume - centre * centre.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d variances = eig.eigenvalues();
  if (!(variances[0] > 0.0) || !(variances[2] <= most_anisotropy * variances[0]) || !variances.allFinite())
    return std::nullopt;
  const Eigen::Matrix3d whiten = eig.operatorInverseSqrt();

  const std::size_t n = canonical.positions.size();
  std::vector<float> whitened(3 * n);
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector3d y = whiten * (Eigen::Vector3d(canonical.positions[v].data()) - centre);
    for (int k = 0; k < 3; ++k) whitened[3 * v + k] = static_cast<float>(y[k]);
  }
  CanonicalMesh out = simplified_copy(canonical.triangles, whitened, n, max_vertices);
  if (out.triangles.empty()) return std::nullopt;
  return out;
}

}  // namespace topomatch
