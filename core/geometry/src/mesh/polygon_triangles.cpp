// Triangulation of the polygons of a mesh file (the paper's section 5 works on triangle meshes, so every n-gon of an input file
// must become triangles that cover exactly the polygon). A fan is exact only
// for convex polygons: an L- or star-shaped face fanned from a bad corner
// gives triangles that overlap and point the wrong way. So each polygon is
// projected on its best-fit plane (Newell normal) and, unless it is convex,
// ear-clipped with cached ear flags: only the two neighbours of a clipped ear
// change status, which keeps the whole O(n^2) (Eberly, "Triangulation by ear
// clipping", 2002, describes the scheme).
#include "polygon_triangles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace topomatch::detail {
namespace {

using Vec3 = std::array<double, 3>;

/// Polygons up to this many corners may get a fan corner (see EarClipper).
constexpr std::size_t max_fan_corners = 32;

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double squared_distance(const Vec3& a, const Vec3& b) {
  const Vec3 d = minus(a, b);
  return dot(d, d);
}

/// Twice the signed area of (o, a, b): positive when they turn counter-clockwise.
double turn(const Vec2& o, const Vec2& a, const Vec2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

bool same_point(const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }

/// The corners in the polygon's plane, and how far a turn must be from zero
/// to be trusted. Projecting costs a few roundings of the polygon's extent, so
/// three corners of one straight edge of the file may come out turning
/// slightly either way; within the slack a turn counts as straight.
struct Plane {
  std::vector<Vec2> q;
  double slack = 0.0;  ///< per unit of the turn's L1 arm lengths

  double margin(const Vec2& o, const Vec2& a, const Vec2& b) const {
    return slack * (std::abs(a.x - o.x) + std::abs(a.y - o.y) + std::abs(b.x - o.x) + std::abs(b.y - o.y));
  }
  /// o, a, b turn counter-clockwise beyond rounding.
  bool left(const Vec2& o, const Vec2& a, const Vec2& b) const { return turn(o, a, b) > margin(o, a, b); }
  /// o, a, b turn counter-clockwise or go straight, up to rounding.
  bool not_right(const Vec2& o, const Vec2& a, const Vec2& b) const { return turn(o, a, b) >= -margin(o, a, b); }
  /// p inside or on the border of the counter-clockwise triangle (a, b, c), up to rounding.
  bool in_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p) const {
    return not_right(a, b, p) && not_right(b, c, p) && not_right(c, a, p);
  }
};

/// The corners in the polygon's plane, counter-clockwise seen from the tip of
/// its Newell normal; no corners when the polygon has no area.
Plane projected(std::span<const Vec3> corners) {
  const std::size_t n = corners.size();
  Vec3 centroid{0.0, 0.0, 0.0};
  for (const Vec3& p : corners)
    for (std::size_t a = 0; a < 3; ++a) centroid[a] += p[a];
  centroid = scaled(centroid, 1.0 / static_cast<double>(n));
  // Relative to the centroid the products stay small, so rounding does not
  // swamp the area of a small polygon far from the origin.
  Vec3 normal{0.0, 0.0, 0.0};
  Vec3 low = corners[0];
  Vec3 high = corners[0];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = cross(minus(corners[i], centroid), minus(corners[(i + 1) % n], centroid));
    for (std::size_t a = 0; a < 3; ++a) {
      normal[a] += c[a];
      low[a] = std::min(low[a], corners[i][a]);
      high[a] = std::max(high[a], corners[i][a]);
    }
  }
  // hypot: squared lengths of coordinates near read_mesh's 1e50 cap overflow.
  const double twice_area = std::hypot(normal[0], normal[1], normal[2]);
  const double extent = std::hypot(high[0] - low[0], high[1] - low[1], high[2] - low[2]);
  if (!(twice_area > 1e-12 * extent * extent) || !std::isfinite(twice_area)) return {};
  Plane plane;
  // About 500 ulps of the extent: far above the projection's rounding, far
  // below any turn a modelled or scanned polygon makes.
  plane.slack = 1e-13 * extent;
  const Vec3 w = scaled(normal, 1.0 / twice_area);
  // u: perpendicular to w and to the axis w is least aligned with; (u, v, w)
  // is right-handed, so the polygon winds counter-clockwise in (u, v).
  std::size_t axis = 0;
  for (std::size_t a = 1; a < 3; ++a)
    if (std::abs(w[a]) < std::abs(w[axis])) axis = a;
  Vec3 e{0.0, 0.0, 0.0};
  e[axis] = 1.0;
  Vec3 u = cross(w, e);
  u = scaled(u, 1.0 / std::sqrt(dot(u, u)));
  const Vec3 v = cross(w, u);
  plane.q.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = minus(corners[i], centroid);
    plane.q[i] = {dot(d, u), dot(d, v)};
  }
  return plane;
}

PolygonTriangles quad_triangles(std::span<const Vec3> p, const Plane& plane) {
  PolygonTriangles out;
  const auto& q = plane.q;
  // A diagonal is inside the quad when both triangles it makes turn the
  // polygon's way; a dart has one such diagonal, a convex quad two.
  const bool d02_inside = plane.left(q[0], q[1], q[2]) && plane.left(q[0], q[2], q[3]);
  const bool d13_inside = plane.left(q[1], q[2], q[3]) && plane.left(q[1], q[3], q[0]);
  // Between two good diagonals the shorter gives the better-shaped triangles.
  bool use02 = squared_distance(p[0], p[2]) <= squared_distance(p[1], p[3]);
  if (d02_inside != d13_inside) use02 = d02_inside;
  out.shape = d02_inside && d13_inside ? PolygonShape::convex
              : d02_inside || d13_inside ? PolygonShape::non_convex
                                         : PolygonShape::self_intersecting;
  if (use02)
    out.triangles = {{0, 1, 2}, {0, 2, 3}};
  else
    out.triangles = {{1, 2, 3}, {1, 3, 0}};
  return out;
}

/// Every corner turns left and the boundary goes around once (a pentagram
/// turns left everywhere too, but twice around).
bool is_convex(const Plane& plane) {
  const auto& q = plane.q;
  const std::size_t n = q.size();
  double winding = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = q[(i + n - 1) % n];
    const Vec2& b = q[i];
    const Vec2& c = q[(i + 1) % n];
    if (!plane.left(a, b, c)) return false;
    const double t = turn(a, b, c);
    const double along = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
    winding += std::atan2(t, along);
  }
  return winding < 3.0 * std::numbers::pi;
}

/// Ear clipping of a counter-clockwise polygon with n >= 4 corners.
class EarClipper {
public:
  explicit EarClipper(const Plane& plane)
      : plane_(plane), q_(plane.q), n_(q_.size()), ring_(n_) {
    for (std::size_t i = 0; i < n_; ++i) {
      ring_[i].prev = (i + n_ - 1) % n_;
      ring_[i].next = (i + 1) % n_;
    }
    for (std::size_t i = 0; i < n_; ++i) update_turn(i);
    refresh_all_ears();
  }

  /// The triangles, and whether some step found no ear (the polygon crosses itself).
  std::pair<std::vector<std::array<std::size_t, 3>>, bool> triangles() {
    std::vector<std::array<std::size_t, 3>> out;
    out.reserve(n_ - 2);
    bool crossed = false;
    // A full round without a cached ear may only mean stale flags; one
    // refresh of all of them settles it, but only while the steps stay
    // within a few n^2, so that a hostile polygon cannot make this cubic.
    const std::uint64_t step_limit = 8 * static_cast<std::uint64_t>(n_) * n_;
    std::size_t remaining = n_;
    std::size_t i = 1;  // the first ear tried is (0, 1, 2)
    std::size_t without_ear = 0;
    while (remaining > 3) {
      if (!ring_[i].ear) {
        i = ring_[i].next;
        if (++without_ear < remaining) continue;
        without_ear = 0;
        if (!refreshed_since_clip_ && steps_ < step_limit) {
          refresh_all_ears();
          continue;
        }
        crossed = true;
        i = most_convex(i);
      }
      out.push_back({ring_[i].prev, i, ring_[i].next});
      // A small polygon goes on from the new neighbour, which clips a fan
      // around corner 0 when it can, in the order the later sorts of
      // read_mesh are quickest on (docs/mesh-input.md). A large one steps
      // past it: a fan corner of degree n makes building the Surface_mesh
      // quadratic.
      i = n_ <= max_fan_corners ? clipped(i) : ring_[clipped(i)].next;
      --remaining;
      without_ear = 0;
    }
    out.push_back({ring_[i].prev, i, ring_[i].next});
    return {std::move(out), crossed};
  }

private:
  void update_turn(std::size_t i) {
    ring_[i].turn = turn(q_[ring_[i].prev], q_[i], q_[ring_[i].next]);
    ring_[i].convex = plane_.left(q_[ring_[i].prev], q_[i], q_[ring_[i].next]);
  }

  bool is_ear(std::size_t i) {
    if (!ring_[i].convex) return false;
    const std::size_t a = ring_[i].prev;
    const std::size_t c = ring_[i].next;
    for (std::size_t j = ring_[c].next; j != a; j = ring_[j].next) {
      ++steps_;
      // In a simple polygon a triangle that holds a corner holds a reflex
      // (or straight) one; a corner at the position of one of the ear's (a
      // vertex the polygon visits twice) touches the ear without entering it.
      if (ring_[j].convex) continue;
      if (same_point(q_[j], q_[a]) || same_point(q_[j], q_[i]) || same_point(q_[j], q_[c])) continue;
      if (plane_.in_triangle(q_[a], q_[i], q_[c], q_[j])) return false;
    }
    return true;
  }

  void refresh_all_ears() {
    std::size_t i = first_;
    do {
      ring_[i].ear = is_ear(i);
      i = ring_[i].next;
    } while (i != first_);
    refreshed_since_clip_ = true;
  }

  /// The corner of the ring from `start` that turns left the most.
  std::size_t most_convex(std::size_t start) const {
    std::size_t best = start;
    for (std::size_t j = ring_[start].next; j != start; j = ring_[j].next)
      if (ring_[j].turn > ring_[best].turn) best = j;
    return best;
  }

  /// Removes corner i from the ring, updates its neighbours; returns the next.
  std::size_t clipped(std::size_t i) {
    const std::size_t a = ring_[i].prev;
    const std::size_t c = ring_[i].next;
    ring_[a].next = c;
    ring_[c].prev = a;
    if (first_ == i) first_ = c;
    update_turn(a);
    update_turn(c);
    ring_[a].ear = is_ear(a);
    ring_[c].ear = is_ear(c);
    refreshed_since_clip_ = false;
    return c;
  }

  const Plane& plane_;
  const std::vector<Vec2>& q_;
  std::size_t n_;
  /// One allocation for all of a corner's state: most polygons are small,
  /// and separate arrays made the allocator a visible part of reading them.
  struct Corner {
    std::size_t prev = 0;
    std::size_t next = 0;
    double turn = 0.0;
    bool convex = false;  ///< turns left beyond rounding
    bool ear = false;
  };
  std::vector<Corner> ring_;
  std::size_t first_ = 0;
  std::uint64_t steps_ = 0;
  bool refreshed_since_clip_ = false;
};

}  // namespace

PolygonTriangles polygon_triangles(std::span<const std::array<double, 3>> corners, std::uint64_t max_work) {
  PolygonTriangles out;
  const std::size_t n = corners.size();
  if (n < 3) return out;
  if (n == 3) {
    out.shape = PolygonShape::convex;
    out.triangles = {{0, 1, 2}};
    return out;
  }
  const Plane plane = projected(corners);
  if (plane.q.empty()) return out;  // degenerate
  if (n == 4) return quad_triangles(corners, plane);
  if (is_convex(plane)) {
    // A zigzag strip rather than a fan: every diagonal of a convex polygon is
    // inside it, and a fan's corner of degree n makes building the
    // Surface_mesh quadratic (CGAL's add_face walks around each vertex).
    out.shape = PolygonShape::convex;
    out.triangles.reserve(n - 2);
    std::size_t low = 0;
    std::size_t high = n - 1;
    for (bool from_low = true; high - low >= 2; from_low = !from_low) {
      if (from_low) {
        out.triangles.push_back({low, low + 1, high});
        ++low;
      } else {
        out.triangles.push_back({low, high - 1, high});
        --high;
      }
    }
    return out;
  }
  if (n > max_work / n) {
    out.shape = PolygonShape::too_complex;
    return out;
  }
  out.work = static_cast<std::uint64_t>(n) * n;
  EarClipper clipper(plane);
  auto [triangles, crossed] = clipper.triangles();
  out.triangles = std::move(triangles);
  out.shape = crossed ? PolygonShape::self_intersecting : PolygonShape::non_convex;
  return out;
}

}  // namespace topomatch::detail
