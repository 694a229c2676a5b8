// Spherical harmonic energies of the Gaussian distance field (Kazhdan et al.
// 2003): the surface is rasterised into a voxel grid, the squared distance
// to it computed exactly on the grid (Felzenszwalb and Huttenlocher's
// separable transform), turned into exp(-d^2 / (2 sigma^2)), and sampled on
// concentric spheres; each sphere's expansion in spherical harmonics is
// computed by Gauss-Legendre quadrature in the polar angle and a discrete
// Fourier sum in the azimuth, and only the norm of each degree is kept,
// which no rotation changes.
#include "topomatch/descriptor/shape_harmonics.hpp"

#include "face_triangles.hpp"
#include "topomatch/mesh/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace topomatch {
namespace {

using Vec = std::array<double, 3>;
using detail::area_of;
using detail::dot;
using detail::sub;
using detail::Triangle;

/// The surface's area centroid and root-mean-square distance from it (the
/// exact integrals over each triangle).
struct Frame {
  Vec centre{};
  double rms = 0.0;
};
Frame frame_of(const std::vector<Triangle>& triangles) {
  Frame f;
  const auto [centre, total] = detail::area_centroid(triangles);
  if (!(total > 0.0)) return f;
  f.centre = centre;
  double second = 0.0;
  for (const Triangle& t : triangles) {
    const Vec a = sub(t.a, f.centre), b = sub(t.b, f.centre), c = sub(t.c, f.centre);
    // The integral of |x|^2 over a triangle is A/6 (a.a + b.b + c.c + a.b + b.c + c.a).
    second += area_of(t) / 6.0 * (dot(a, a) + dot(b, b) + dot(c, c) + dot(a, b) + dot(b, c) + dot(c, a));
  }
  f.rms = std::sqrt(second / total);
  return f;
}

constexpr std::size_t grid = shape_grid;
constexpr double half = grid / 2.0;
/// Larger than any squared distance on the grid.
constexpr double far = 4.0 * grid * grid;

std::size_t cell(std::size_t x, std::size_t y, std::size_t z) { return (z * grid + y) * grid + x; }

/// Marks every cell a surface point falls in: each triangle sampled on a
/// barycentric lattice finer than half a cell. Coordinates are in cells,
/// the centre at the middle of the grid.
std::vector<double> rasterised(const std::vector<Triangle>& triangles, const Frame& frame, double cell_size) {
  std::vector<double> d2(grid * grid * grid, far);
  auto to_grid = [&](const Vec& p) {
    return Vec{(p[0] - frame.centre[0]) / cell_size + half, (p[1] - frame.centre[1]) / cell_size + half,
               (p[2] - frame.centre[2]) / cell_size + half};
  };
  auto mark = [&](const Vec& g) {
    if (g[0] < 0.0 || g[1] < 0.0 || g[2] < 0.0 || g[0] >= grid || g[1] >= grid || g[2] >= grid) return;
    d2[cell(static_cast<std::size_t>(g[0]), static_cast<std::size_t>(g[1]), static_cast<std::size_t>(g[2]))] = 0.0;
  };
  for (const Triangle& t : triangles) {
    const Vec a = to_grid(t.a), b = to_grid(t.b), c = to_grid(t.c);
    const Vec u = sub(b, a), v = sub(c, a), w = sub(c, b);
    const double longest = std::sqrt(std::max({dot(u, u), dot(v, v), dot(w, w)}));
    // A triangle longer than the grid is clipped by mark(); the lattice is
    // capped so that a degenerate far corner cannot cost more than the grid.
    const auto steps = static_cast<std::size_t>(std::min(std::ceil(2.0 * longest), 4.0 * grid)) + 1;
    for (std::size_t i = 0; i <= steps; ++i)
      for (std::size_t j = 0; i + j <= steps; ++j) {
        const double s = static_cast<double>(i) / steps, r = static_cast<double>(j) / steps;
        mark({a[0] + s * u[0] + r * v[0], a[1] + s * u[1] + r * v[1], a[2] + s * u[2] + r * v[2]});
      }
  }
  return d2;
}

/// One line of the squared Euclidean distance transform (Felzenszwalb and
/// Huttenlocher 2012): the lower envelope of the parabolas (x - q)^2 + f(q).
void transform_line(std::vector<double>& f, std::vector<double>& out, std::vector<std::size_t>& v,
                    std::vector<double>& z) {
  const std::size_t n = f.size();
  std::size_t k = 0;
  v[0] = 0;
  z[0] = -far;
  z[1] = far;
  for (std::size_t q = 1; q < n; ++q) {
    double s;
    for (;;) {
      const double p = static_cast<double>(v[k]), qd = static_cast<double>(q);
      s = ((f[q] + qd * qd) - (f[v[k]] + p * p)) / (2.0 * (qd - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {
      v[0] = q;
      z[0] = -far;
      z[1] = far;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = far;
  }
  k = 0;
  for (std::size_t q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<double>(q)) ++k;
    const double d = static_cast<double>(q) - static_cast<double>(v[k]);
    out[q] = d * d + f[v[k]];
  }
}

void distance_transform(std::vector<double>& d2) {
  std::vector<double> line(grid), out(grid), z(grid + 1);
  std::vector<std::size_t> v(grid);
  const std::array<std::size_t, 3> stride{1, grid, grid * grid};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::size_t step = stride[axis];
    const std::size_t o1 = stride[(axis + 1) % 3], o2 = stride[(axis + 2) % 3];
    for (std::size_t i = 0; i < grid; ++i)
      for (std::size_t j = 0; j < grid; ++j) {
        const std::size_t base = i * o1 + j * o2;
        for (std::size_t q = 0; q < grid; ++q) line[q] = d2[base + q * step];
        transform_line(line, out, v, z);
        for (std::size_t q = 0; q < grid; ++q) d2[base + q * step] = out[q];
      }
  }
}

/// Trilinear interpolation of the field, given at cell centres, at grid
/// coordinates g (0 outside the grid, where the field has decayed).
double sample(const std::vector<double>& field, const Vec& g) {
  const Vec u{g[0] - 0.5, g[1] - 0.5, g[2] - 0.5};
  if (u[0] < 0.0 || u[1] < 0.0 || u[2] < 0.0 || u[0] >= grid - 1 || u[1] >= grid - 1 || u[2] >= grid - 1) return 0.0;
  const auto x = static_cast<std::size_t>(u[0]), y = static_cast<std::size_t>(u[1]), z = static_cast<std::size_t>(u[2]);
  const double fx = u[0] - x, fy = u[1] - y, fz = u[2] - z;
  double out = 0.0;
  for (std::size_t k = 0; k < 8; ++k) {
    const std::size_t dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const double w = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy) * (dz ? fz : 1.0 - fz);
    out += w * field[cell(x + dx, y + dy, z + dz)];
  }
  return out;
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
/// Twice the bands each way: the field is not band-limited, and its higher
/// degrees must not alias into the ones kept.
constexpr std::size_t polar_nodes = 2 * shape_bands;
constexpr std::size_t azimuth_nodes = 4 * shape_bands;
struct Quadrature {
  std::array<double, polar_nodes> x{}, w{};
};
Quadrature gauss_legendre() {
  Quadrature q;
  const std::size_t n = polar_nodes;
  for (std::size_t i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (static_cast<double>(i) + 0.75) / (static_cast<double>(n) + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (std::size_t k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / static_cast<double>(k);
        p0 = p1;
        p1 = p2;
      }
      derivative = static_cast<double>(n) * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / derivative;
      x -= dx;
      if (std::fabs(dx) < 1e-15) break;
    }
    q.x[i] = x;
    q.w[i] = 2.0 / ((1.0 - x * x) * derivative * derivative);
  }
  return q;
}

/// The orthonormal associated Legendre functions P_l^m(x), l, m < shape_bands,
/// at [l * shape_bands + m] (so that Y_lm = P_l^m(cos theta) e^{i m phi}).
std::array<double, shape_bands * shape_bands> legendre(double x) {
  std::array<double, shape_bands * shape_bands> p{};
  const double s = std::sqrt(std::max(0.0, 1.0 - x * x));
  double pmm = std::sqrt(0.25 / std::numbers::pi);
  for (std::size_t m = 0; m < shape_bands; ++m) {
    if (m > 0) pmm *= -std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * s;
    p[m * shape_bands + m] = pmm;
    if (m + 1 < shape_bands) p[(m + 1) * shape_bands + m] = x * std::sqrt(2.0 * m + 3.0) * pmm;
    for (std::size_t l = m + 2; l < shape_bands; ++l) {
      const double ll = static_cast<double>(l * l), mm = static_cast<double>(m * m);
      const double a = std::sqrt((4.0 * ll - 1.0) / (ll - mm));
      const double b = std::sqrt(((l - 1.0) * (l - 1.0) - mm) / (4.0 * (l - 1.0) * (l - 1.0) - 1.0));
      p[l * shape_bands + m] = a * (x * p[(l - 1) * shape_bands + m] - b * p[(l - 2) * shape_bands + m]);
    }
  }
  return p;
}

}  // namespace

std::vector<float> shape_harmonics(const Mesh& mesh) {
  const auto triangles = detail::face_triangles(mesh);
  const Frame frame = frame_of(triangles);
  if (!(frame.rms > 0.0) || !std::isfinite(frame.rms)) return {};
  // The grid's half-width, half a grid of cells, is shape_extent_rms r_rms.
  const double cell_size = shape_extent_rms * frame.rms / half;
  std::vector<double> field = rasterised(triangles, frame, cell_size);
  distance_transform(field);
  const double sigma = shape_sigma_voxels;
  for (double& d : field) d = std::exp(-d / (2.0 * sigma * sigma));

  static const Quadrature quadrature = gauss_legendre();
  std::array<std::array<double, shape_bands * shape_bands>, polar_nodes> polar{};
  for (std::size_t j = 0; j < polar_nodes; ++j) polar[j] = legendre(quadrature.x[j]);
  std::array<double, azimuth_nodes> cos_phi{}, sin_phi{};
  for (std::size_t k = 0; k < azimuth_nodes; ++k) {
    const double phi = 2.0 * std::numbers::pi * static_cast<double>(k) / azimuth_nodes;
    cos_phi[k] = std::cos(phi);
    sin_phi[k] = std::sin(phi);
  }

  std::vector<float> out;
  out.reserve(shape_shells * shape_bands);
  std::array<double, azimuth_nodes> ring{};
  for (std::size_t shell = 0; shell < shape_shells; ++shell) {
    const double radius = (static_cast<double>(shell) + 0.5) * half / shape_shells;
    // c_lm = sum_j w_j P_l^m(x_j) F_m(j), F_m(j) = 2 pi / K sum_k f e^{-i m phi_k}.
    std::array<double, shape_bands * shape_bands> re{}, im{};
    for (std::size_t j = 0; j < polar_nodes; ++j) {
      const double x = quadrature.x[j], s = std::sqrt(std::max(0.0, 1.0 - x * x));
      for (std::size_t k = 0; k < azimuth_nodes; ++k)
        ring[k] = sample(field, {half + radius * s * cos_phi[k], half + radius * s * sin_phi[k], half + radius * x});
      for (std::size_t m = 0; m < shape_bands; ++m) {
        double fr = 0.0, fi = 0.0;
        for (std::size_t k = 0; k < azimuth_nodes; ++k) {
          const std::size_t t = (m * k) % azimuth_nodes;
          fr += ring[k] * cos_phi[t];
          fi -= ring[k] * sin_phi[t];
        }
        const double scale = quadrature.w[j] * 2.0 * std::numbers::pi / azimuth_nodes;
        for (std::size_t l = m; l < shape_bands; ++l) {
          re[l * shape_bands + m] += scale * polar[j][l * shape_bands + m] * fr;
          im[l * shape_bands + m] += scale * polar[j][l * shape_bands + m] * fi;
        }
      }
    }
    for (std::size_t l = 0; l < shape_bands; ++l) {
      double energy = 0.0;
      for (std::size_t m = 0; m <= l; ++m) {
        const double e = re[l * shape_bands + m] * re[l * shape_bands + m] + im[l * shape_bands + m] * im[l * shape_bands + m];
        energy += m == 0 ? e : 2.0 * e;
      }
      out.push_back(static_cast<float>(std::sqrt(energy)));
    }
  }
  return out;
}

}  // namespace topomatch
