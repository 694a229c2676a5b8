#include "topomatch/spectral/intrinsic_triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>

namespace topomatch {
namespace {

/// Area of a triangle with side lengths a, b, c (Kahan's stable Heron).
double heron(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);  // a >= b >= c
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

/// cot of the angle opposite side `a` in the triangle (a, b, c).
double cot_opposite(double a, double b, double c) {
  const double area = heron(a, b, c);
  if (!(area > 0.0)) return 0.0;
  return (b * b + c * c - a * a) / (4.0 * area);
}

std::size_t next(std::size_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
std::size_t prev(std::size_t h) { return h - h % 3 + (h % 3 + 2) % 3; }

/// Whether the interior halfedge h's edge is locally Delaunay.
bool is_delaunay(const IntrinsicTriangulation& t, std::size_t h) {
  const auto o = static_cast<std::size_t>(t.twin[h]);
  const double l = t.lengths[h];
  const double cot0 = cot_opposite(l, t.lengths[next(h)], t.lengths[prev(h)]);
  const double cot1 = cot_opposite(l, t.lengths[next(o)], t.lengths[prev(o)]);
  return cot0 + cot1 >= -1e-10;
}

/// Flips the edge of interior halfedge h (faces (i, j, k) and (j, i, l)) into
/// (k, i, l) and (l, j, k), with the new diagonal's length from the two
/// triangles laid out in the plane.
void flip(IntrinsicTriangulation& t, std::size_t h) {
  const auto o = static_cast<std::size_t>(t.twin[h]);
  const std::size_t f0 = h / 3, f1 = o / 3;
  const std::uint32_t i = t.faces[f0][h % 3], j = t.faces[f0][(h % 3 + 1) % 3];
  const std::uint32_t k = t.faces[f0][(h % 3 + 2) % 3], l = t.faces[f1][(o % 3 + 2) % 3];
  const std::size_t jk = next(h), ki = prev(h), il = next(o), lj = prev(o);
  const double l_ij = t.lengths[h], l_jk = t.lengths[jk], l_ki = t.lengths[ki];
  const double l_il = t.lengths[il], l_lj = t.lengths[lj];
  // i at the origin, j on the x axis, k above it, l below.
  const double kx = (l_ki * l_ki - l_jk * l_jk + l_ij * l_ij) / (2.0 * l_ij);
  const double ky = std::sqrt(std::max(0.0, l_ki * l_ki - kx * kx));
  const double lx = (l_il * l_il - l_lj * l_lj + l_ij * l_ij) / (2.0 * l_ij);
  const double ly = -std::sqrt(std::max(0.0, l_il * l_il - lx * lx));
  const double diagonal = std::hypot(kx - lx, ky - ly);

  const std::int64_t twin_jk = t.twin[jk], twin_ki = t.twin[ki], twin_il = t.twin[il], twin_lj = t.twin[lj];
  t.faces[f0] = {k, i, l};
  t.faces[f1] = {l, j, k};
  const auto set = [&](std::size_t at, double length, std::int64_t twin) {
    t.lengths[at] = length;
    t.twin[at] = twin;
    if (twin >= 0) t.twin[static_cast<std::size_t>(twin)] = static_cast<std::int64_t>(at);
  };
  set(3 * f0 + 0, l_ki, twin_ki);
  set(3 * f0 + 1, l_il, twin_il);
  set(3 * f1 + 0, l_lj, twin_lj);
  set(3 * f1 + 1, l_jk, twin_jk);
  t.lengths[3 * f0 + 2] = t.lengths[3 * f1 + 2] = diagonal;
  t.twin[3 * f0 + 2] = static_cast<std::int64_t>(3 * f1 + 2);
  t.twin[3 * f1 + 2] = static_cast<std::int64_t>(3 * f0 + 2);
}

}  // namespace

double IntrinsicTriangulation::area() const {
  double total = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) total += heron(lengths[3 * f], lengths[3 * f + 1], lengths[3 * f + 2]);
  return total;
}

// One function on purpose: the edge-flip loop and its queue, the mollification
// that precedes it and the lengths it updates are one algorithm (Sharp and
// Crane's Delaunay flips); its helpers above are the per-edge steps.
IntrinsicTriangulation intrinsic_triangulation(const CanonicalMesh& mesh, const IntrinsicOptions& options) {
  IntrinsicTriangulation t;
  t.vertex_count = mesh.positions.size();
  t.faces = mesh.triangles;
  t.lengths.resize(3 * t.faces.size());
  t.twin.assign(3 * t.faces.size(), -1);
  std::unordered_map<std::uint64_t, std::size_t> open;  // directed edge (a, b) -> its halfedge, while b -> a is unseen
  open.reserve(3 * t.faces.size());
  const auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; };
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = t.faces[f][c], b = t.faces[f][(c + 1) % 3];
      const std::size_t h = 3 * f + c;
      const auto& p = mesh.positions[a];
      const auto& q = mesh.positions[b];
      t.lengths[h] = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      if (auto it = open.find(key(b, a)); it != open.end()) {
        t.twin[h] = static_cast<std::int64_t>(it->second);
        t.twin[it->second] = static_cast<std::int64_t>(h);
        open.erase(it);
      } else {
        open.emplace(key(a, b), h);
      }
    }
  }

  if (options.mollify > 0.0 && !t.lengths.empty()) {
    double mean = 0.0;
    for (const double l : t.lengths) mean += l;
    mean /= static_cast<double>(t.lengths.size());
    const double delta = options.mollify * mean;
    double grow = 0.0;
    for (std::size_t f = 0; f < t.faces.size(); ++f) {
      for (int c = 0; c < 3; ++c) {
        const double a = t.lengths[3 * f + c], b = t.lengths[3 * f + (c + 1) % 3], d = t.lengths[3 * f + (c + 2) % 3];
        grow = std::max(grow, delta - (b + d - a));
      }
    }
    if (grow > 0.0)
      for (double& l : t.lengths) l += grow;
  }

  if (options.delaunay) {
    std::deque<std::size_t> queue;
    std::vector<std::uint8_t> queued(t.lengths.size(), 0);
    for (std::size_t h = 0; h < t.lengths.size(); ++h) {
      if (t.twin[h] >= 0 && h < static_cast<std::size_t>(t.twin[h])) {
        queue.push_back(h);
        queued[h] = 1;
      }
    }
    // Every flip strictly lowers a Delaunay energy, so the loop ends; the
    // cap only guards against rounding cycling between two near-equal states.
    const std::size_t max_flips = 50 * t.lengths.size() + 1000;
    while (!queue.empty() && t.flips < max_flips) {
      const std::size_t h = queue.front();
      queue.pop_front();
      queued[h] = 0;
      if (t.twin[h] < 0 || is_delaunay(t, h)) continue;
      // Two faces over the same two edges (a vertex of degree 2): no other diagonal.
      const auto o = static_cast<std::size_t>(t.twin[h]);
      if (t.faces[h / 3][(h % 3 + 2) % 3] == t.faces[o / 3][(o % 3 + 2) % 3]) continue;
      const std::size_t f0 = h / 3, f1 = static_cast<std::size_t>(t.twin[h]) / 3;
      flip(t, h);
      ++t.flips;
      for (const std::size_t f : {f0, f1}) {
        for (std::size_t c = 0; c < 3; ++c) {
          std::size_t g = 3 * f + c;
          if (t.twin[g] < 0) continue;
          g = std::min(g, static_cast<std::size_t>(t.twin[g]));
          if (!queued[g]) {
            queued[g] = 1;
            queue.push_back(g);
          }
        }
      }
    }
  }
  return t;
}

}  // namespace topomatch
