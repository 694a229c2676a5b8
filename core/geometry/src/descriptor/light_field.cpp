// Silhouettes and their Zernike moments. The principal frame is the
// eigenvectors of the surface's second moment about its area centroid. Each
// view's image is the union of the triangles' orthographic projections,
// filled at pixel centres; the moments are sums of the conjugate Zernike
// polynomials over the filled pixels inside the unit disk, each polynomial
// tabulated once per pixel.
#include "topomatch/descriptor/light_field.hpp"

#include "face_triangles.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstddef>
#include <numbers>

namespace topomatch {
namespace {

using Vec = std::array<double, 3>;
using detail::dot;
using detail::sub;
using detail::Triangle;

constexpr std::size_t pixels = light_field_pixels;
constexpr std::size_t moments = light_field_moments;

Vec cross(const Vec& p, const Vec& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
Vec unit(const Vec& p) {
  const double l = std::sqrt(dot(p, p));
  return {p[0] / l, p[1] / l, p[2] / l};
}

/// conj(V_nm) at every pixel centre (0 outside the unit disk), pixel-major,
/// times (n + 1) / pi and the pixel's area, so that a moment is a plain sum.
struct ZernikeTable {
  std::vector<std::complex<float>> values;
  ZernikeTable() : values(pixels * pixels * moments) {
    std::array<std::array<int, 2>, moments> nm{};
    std::size_t k = 0;
    for (int n = 0; n <= static_cast<int>(light_field_order); ++n)
      for (int m = n % 2; m <= n; m += 2) nm[k++] = {n, m};
    auto factorial = [](int x) {
      double r = 1.0;
      for (int i = 2; i <= x; ++i) r *= i;
      return r;
    };
    const double cell = 2.0 / static_cast<double>(pixels);
    for (std::size_t y = 0; y < pixels; ++y)
      for (std::size_t x = 0; x < pixels; ++x) {
        const double u = (static_cast<double>(x) + 0.5) * cell - 1.0, v = (static_cast<double>(y) + 0.5) * cell - 1.0;
        const double rho = std::sqrt(u * u + v * v), theta = std::atan2(v, u);
        if (rho > 1.0) continue;
        for (std::size_t j = 0; j < moments; ++j) {
          const auto [n, m] = nm[j];
          double radial = 0.0;
          for (int s = 0; s <= (n - m) / 2; ++s)
            radial += (s % 2 == 0 ? 1.0 : -1.0) * factorial(n - s) /
                      (factorial(s) * factorial((n + m) / 2 - s) * factorial((n - m) / 2 - s)) * std::pow(rho, n - 2 * s);
          const double scale = (n + 1) / std::numbers::pi * cell * cell * radial;
          values[(y * pixels + x) * moments + j] = {static_cast<float>(scale * std::cos(m * theta)),
                                                    static_cast<float>(-scale * std::sin(m * theta))};
        }
      }
  }
};

/// The surface as indexed triangles: each vertex projected once per view.
struct IndexedSurface {
  std::vector<Vec> points;
  std::vector<std::array<std::uint32_t, 3>> faces;

  /// The faces as corner coordinates: detail::face_triangles(mesh), without
  /// walking the mesh again.
  std::vector<Triangle> triangles() const {
    std::vector<Triangle> out;
    out.reserve(faces.size());
    for (const auto& f : faces) out.push_back({points[f[0]], points[f[1]], points[f[2]]});
    return out;
  }
};
IndexedSurface indexed(const Mesh& mesh) {
  IndexedSurface out;
  std::vector<std::uint32_t> slot(mesh.num_vertices(), 0);
  for (const VertexIndex v : mesh.vertices()) {
    slot[v.idx()] = static_cast<std::uint32_t>(out.points.size());
    const Point3& p = mesh.point(v);
    out.points.push_back({p.x(), p.y(), p.z()});
  }
  for (const FaceIndex f : mesh.faces()) {
    std::array<std::uint32_t, 3> corner{};
    std::size_t n = 0;
    for (const VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (n == 3) break;
      corner[n++] = slot[v.idx()];
    }
    if (n == 3) out.faces.push_back(corner);
  }
  return out;
}

/// The silhouette along `axis`: 1 where a pixel centre lies in a triangle's projection.
void silhouette(const IndexedSurface& surface, const Vec& centre, double radius, const Vec& axis,
                std::vector<std::array<double, 2>>& projected, std::vector<unsigned char>& image) {
  const Vec helper = std::fabs(axis[0]) < 0.9 ? Vec{1.0, 0.0, 0.0} : Vec{0.0, 1.0, 0.0};
  const Vec e1 = unit(cross(axis, helper)), e2 = cross(axis, e1);
  const double to_pixels = 0.5 * static_cast<double>(pixels) / radius;
  std::fill(image.begin(), image.end(), 0);
  projected.resize(surface.points.size());
  for (std::size_t i = 0; i < surface.points.size(); ++i) {
    const Vec d = sub(surface.points[i], centre);
    projected[i] = {dot(d, e1) * to_pixels + 0.5 * pixels, dot(d, e2) * to_pixels + 0.5 * pixels};
  }
  const double last = static_cast<double>(pixels) - 1.0;
  for (const auto& f : surface.faces) {
    const auto &a = projected[f[0]], &b = projected[f[1]], &c = projected[f[2]];
    // Pixel centres x + 1/2 within the triangle's bounds; most triangles of
    // a fine mesh hold none.
    const double xmin = std::ceil(std::min({a[0], b[0], c[0]}) - 0.5), xmax = std::floor(std::max({a[0], b[0], c[0]}) - 0.5);
    const double ymin = std::ceil(std::min({a[1], b[1], c[1]}) - 0.5), ymax = std::floor(std::max({a[1], b[1], c[1]}) - 0.5);
    if (!(xmin <= xmax && ymin <= ymax)) continue;
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area == 0.0 || !std::isfinite(area)) continue;
    const double sign = area > 0.0 ? 1.0 : -1.0;
    const auto x0 = static_cast<std::size_t>(std::clamp(xmin, 0.0, last)), x1 = static_cast<std::size_t>(std::clamp(xmax, -1.0, last) + 1.0);
    const auto y0 = static_cast<std::size_t>(std::clamp(ymin, 0.0, last)), y1 = static_cast<std::size_t>(std::clamp(ymax, -1.0, last) + 1.0);
    auto edge = [sign](const std::array<double, 2>& p, const std::array<double, 2>& q, double x, double y) {
      return sign * ((q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]));
    };
    for (std::size_t y = y0; y < y1; ++y)
      for (std::size_t x = x0; x < x1; ++x) {
        const double px = static_cast<double>(x) + 0.5, py = static_cast<double>(y) + 0.5;
        if (edge(a, b, px, py) >= 0.0 && edge(b, c, px, py) >= 0.0 && edge(c, a, px, py) >= 0.0) image[y * pixels + x] = 1;
      }
  }
}

/// The surface's principal axes, largest second moment first (the exact
/// integral of x x^T over each triangle: A / 12 (a a^T + b b^T + c c^T + s s^T),
/// s = a + b + c, about the centroid).
std::array<Vec, 3> principal_axes(const std::vector<Triangle>& triangles, const Vec& centre) {
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Triangle& t : triangles) {
    const Vec a = sub(t.a, centre), b = sub(t.b, centre), c = sub(t.c, centre);
    const Eigen::Vector3d x(a[0], a[1], a[2]), y(b[0], b[1], b[2]), z(c[0], c[1], c[2]), s = x + y + z;
    second += detail::area_of(t) / 12.0 * (x * x.transpose() + y * y.transpose() + z * z.transpose() + s * s.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(second);
  std::array<Vec, 3> axes{};
  if (eig.info() != Eigen::Success) return {Vec{1.0, 0.0, 0.0}, Vec{0.0, 1.0, 0.0}, Vec{0.0, 0.0, 1.0}};
  for (int k = 0; k < 3; ++k) {
    const auto v = eig.eigenvectors().col(2 - k);  // eigenvalues ascend
    axes[static_cast<std::size_t>(k)] = {v[0], v[1], v[2]};
  }
  return axes;
}

}  // namespace

std::vector<float> light_field(const Mesh& mesh) {
  const IndexedSurface surface = indexed(mesh);
  const auto triangles = surface.triangles();
  const auto [centre, total] = detail::area_centroid(triangles);
  if (!(total > 0.0) || !std::isfinite(total)) return {};
  double radius = 0.0;
  for (const Triangle& t : triangles)
    for (const Vec& p : {t.a, t.b, t.c}) radius = std::max(radius, std::sqrt(dot(sub(p, centre), sub(p, centre))));
  if (!(radius > 0.0) || !std::isfinite(radius)) return {};
  const auto axes = principal_axes(triangles, centre);
  std::vector<std::array<double, 2>> projected;

  static const ZernikeTable table;
  std::vector<float> out;
  out.reserve(light_field_floats);
  std::vector<unsigned char> image(pixels * pixels);
  for (const Direction& d : light_field_directions()) {
    Vec view{};
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t c = 0; c < 3; ++c) view[c] += d[k] * axes[k][c];
    silhouette(surface, centre, radius, unit(view), projected, image);
    std::array<std::complex<double>, moments> sum{};
    for (std::size_t p = 0; p < image.size(); ++p) {
      if (!image[p]) continue;
      const std::complex<float>* v = &table.values[p * moments];
      for (std::size_t j = 0; j < moments; ++j) sum[j] += std::complex<double>(v[j]);
    }
    for (const auto& s : sum) out.push_back(static_cast<float>(std::abs(s)));
  }
  return out;
}

}  // namespace topomatch
