// Section 3.2.2: angle-deficit Gaussian curvature (Meyer et al.), its
// normalization 1 - 1/(1+|K|), and the banded sums V(t) around a topological point.
#include "topomatch/descriptor/curvature_distribution.hpp"
#include "topomatch/geodesic/distance_solver.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace topomatch {
namespace {

double corner_angle(const std::array<double, 3>& at, const std::array<double, 3>& p, const std::array<double, 3>& q) {
  const double ux = p[0] - at[0], uy = p[1] - at[1], uz = p[2] - at[2];
  const double vx = q[0] - at[0], vy = q[1] - at[1], vz = q[2] - at[2];
  const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
  // atan2 of |u x v| and u . v stays accurate for angles near 0 and pi.
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ux * vx + uy * vy + uz * vz);
}

}  // namespace

std::vector<double> angle_deficits(const MeshGraph& graph) {
  const std::size_t n = graph.vertex_count();
  std::vector<double> k(n, 0.0);
  for (std::uint32_t v = 0; v < n; ++v) {
    const auto ring = graph.ring(v);
    if (ring.size() < 2) continue;
    const bool open = graph.on_boundary[v] != 0;
    const std::size_t corners = open ? ring.size() - 1 : ring.size();
    double sum = 0.0;
    for (std::size_t i = 0; i < corners; ++i) {
      sum += corner_angle(graph.positions[v], graph.positions[ring[i]], graph.positions[ring[(i + 1) % ring.size()]]);
    }
    k[v] = (open ? std::numbers::pi : 2.0 * std::numbers::pi) - sum;
  }
  return k;
}

std::vector<double> normalized_curvature(std::span<const double> angle_deficits) {
  std::vector<double> out(angle_deficits.size());
  std::transform(angle_deficits.begin(), angle_deficits.end(), out.begin(),
                 [](double k) { return 1.0 - 1.0 / (1.0 + std::abs(k)); });
  return out;
}

std::vector<double> curvature_distribution(std::span<const double> dist, std::span<const double> curvature, int bands) {
  assert(bands >= 1 && dist.size() == curvature.size());
  std::vector<double> v(static_cast<std::size_t>(bands), 0.0);
  double c = 0.0;
  for (double d : dist) {
    if (d < unreachable) c = std::max(c, d);
  }
  if (!(c > 0.0)) return v;
  const double scale = bands / c;
  for (std::size_t q = 0; q < dist.size(); ++q) {
    if (!(dist[q] < unreachable)) continue;
    const auto i = std::min(static_cast<std::size_t>(dist[q] * scale), v.size() - 1);
    v[i] += curvature[q];
  }
  double total = 0.0;
  for (double w : v) total += w;
  if (total > 0.0) {
    for (double& w : v) w /= total;
  }
  return v;
}

}  // namespace topomatch
