// Implicit functions of the generated shapes and the creature layout.
// Not from the paper: these shapes are test inputs with known topology for the
// Reeb-graph matcher of Tam, Lau & Ngo (CGI 2004), whose section 5 evaluates on
// deformed articulated models; a creature here is such a model whose limb tips
// and junctions are known by construction.
//
// A creature is a capsule body plus k limbs of two capsules each, joined by a
// polynomial smooth-min so that junctions are smooth saddles. The pose sets the
// two joint angles of every limb (root swing and elbow bend); layouts where a
// limb would come near another limb or fold back to the body are rejected and
// redrawn, so the surface is always genus 0 with one component.
#include "shape_field.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace topomatch {

namespace detail {
namespace {

constexpr double degrees = std::numbers::pi / 180.0;

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalized(const Vec3& a) { return (1.0 / norm(a)) * a; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Polynomial (quadratic) smooth minimum: equal to min(a, b) when they differ
/// by more than k, and a C1 blend of width k otherwise.
double smooth_min(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

double capsule_value(const Vec3& p, const Capsule& c) { return distance_to_segment(p, c.a, c.b) - c.radius; }

/// Closest distance between segments [p0, p1] and [q0, q1] (clamped
/// parameters; both segments have non-zero length here).
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = dot(d1, d1);
  const double e = dot(d2, d2);
  const double f = dot(d2, r);
  const double c = dot(d1, r);
  const double b = dot(d1, d2);
  const double denom = a * e - b * b;
  double s = denom > 1e-12 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return norm((p0 + s * d1) - (q0 + t * d2));
}

double torus_value(const Vec3& p, const Vec3& centre, double major, double minor) {
  const double dx = p[0] - centre[0];
  const double dy = p[1] - centre[1];
  const double ring = std::sqrt(dx * dx + dy * dy) - major;
  return std::sqrt(ring * ring + (p[2] - centre[2]) * (p[2] - centre[2])) - minor;
}

/// Distance bound for an ellipsoid (exact on the surface, gradient close to 1
/// near it), which is all the mesher and the projection need.
double ellipsoid_value(const Vec3& p, const std::array<double, 3>& r) {
  const Vec3 q{p[0] / r[0], p[1] / r[1], p[2] / r[2]};
  const Vec3 q2{q[0] / r[0], q[1] / r[1], q[2] / r[2]};
  const double k0 = norm(q);
  const double k1 = norm(q2);
  if (k1 < 1e-12) return -std::min({r[0], r[1], r[2]});
  return k0 * (k0 - 1.0) / k1;
}

/// splitmix64: a fixed, portable PRNG so that every platform draws the same
/// angles for the same (species, pose, seed).
class SplitMix64 {
public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [lo, hi), from the top 53 bits.
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }

private:
  std::uint64_t state_;
};

std::uint64_t mixed(std::initializer_list<std::uint64_t> values) {
  std::uint64_t h = 0x51ed2701a3c4f9b7ULL;
  for (const std::uint64_t v : values) h = SplitMix64(h ^ v).next();
  return h;
}

/// A limb-length/thickness family. Lengths are along the limb axis in body
/// units (body radius about 0.5).
struct Species {
  double body_half_length;  ///< half the body capsule's axis
  double body_radius;
  double limb_scale;       ///< multiplies every limb's axis length
  double limb_radius;      ///< tube radius of a leg (other slots scale it)
  double upper_fraction;   ///< share of the axis length in the upper segment
};

constexpr std::array<Species, creature_species_count> species_table{{
    {1.00, 0.45, 1.00, 0.14, 0.50},  // 0: medium limbs
    {1.00, 0.45, 1.50, 0.10, 0.45},  // 1: long and thin
    {1.00, 0.45, 0.70, 0.20, 0.55},  // 2: short and thick
    {1.30, 0.40, 1.20, 0.17, 0.50},  // 3: long body, sturdy limbs
    {0.80, 0.55, 1.90, 0.09, 0.50},  // 4: round body, very long thin limbs
    {1.10, 0.50, 0.90, 0.12, 0.40},  // 5: short upper segment
}};
static_assert(species_table.size() == creature_species_count);

/// Where a limb sits on the body and which way it bends. Limbs 0..k-1 take
/// the first k slots, so adding a limb never moves the others.
struct Slot {
  double axial;        ///< attachment along the body axis, in half-lengths (-1 tail .. 1 head)
  Vec3 direction;      ///< rest direction (outward from the body; normalised on use)
  Vec3 bend_towards;   ///< the elbow bends towards this side
  double length_factor;
  double radius_factor;
};

constexpr std::array<Slot, 8> slots{{
    {1.0, {1.0, 0.0, 0.6}, {0.0, 0.0, -1.0}, 0.75, 1.3},     // neck and head, bends down
    {-1.0, {-1.0, 0.0, 0.4}, {0.0, 0.0, 1.0}, 1.10, 0.8},    // tail, curls up
    {0.6, {0.0, 0.8, -1.0}, {1.0, 0.0, 0.0}, 1.00, 1.0},     // front left leg
    {0.6, {0.0, -0.8, -1.0}, {1.0, 0.0, 0.0}, 1.00, 1.0},    // front right leg
    {-0.6, {0.0, 0.8, -1.0}, {-1.0, 0.0, 0.0}, 1.00, 1.0},   // back left leg
    {-0.6, {0.0, -0.8, -1.0}, {-1.0, 0.0, 0.0}, 1.00, 1.0},  // back right leg
    {0.1, {0.0, 1.0, 0.7}, {1.0, 0.0, 0.0}, 0.85, 0.9},      // left arm
    {0.1, {0.0, -1.0, 0.7}, {1.0, 0.0, 0.0}, 0.85, 0.9},     // right arm
}};

/// Joint angles of one limb (radians).
struct LimbPose {
  double swing_u = 0.0;   ///< root joint, about one axis across the rest direction
  double swing_w = 0.0;   ///< root joint, about the other
  double bend = 0.0;      ///< elbow
  double bend_twist = 0.0;  ///< turns the elbow's bending plane about the upper segment
};

constexpr double max_swing = 20.0 * degrees;
constexpr double max_bend = 55.0 * degrees;
constexpr double max_twist = 25.0 * degrees;

LimbPose drawn_pose(SplitMix64& rng) {
  LimbPose pose;
  pose.swing_u = rng.uniform(-max_swing, max_swing);
  pose.swing_w = rng.uniform(-max_swing, max_swing);
  pose.bend = rng.uniform(5.0 * degrees, max_bend);
  pose.bend_twist = rng.uniform(-max_twist, max_twist);
  return pose;
}

/// Two unit vectors completing `d` to an orthonormal frame.
std::pair<Vec3, Vec3> perpendiculars(const Vec3& d) {
  const Vec3 helper = std::abs(d[0]) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 u = normalized(cross(d, helper));
  return {u, cross(d, u)};
}

struct LimbShape {
  double upper = 0.0;  ///< axis length of the upper segment
  double lower = 0.0;
  double radius = 0.0;
};

Limb posed_limb(const Capsule& body, const Slot& slot, const LimbShape& shape, const LimbPose& pose) {
  const Vec3 rest = normalized(slot.direction);
  const double half = body.b[0];
  const Vec3 centre{slot.axial * half, 0.0, 0.0};
  Limb limb;
  limb.attachment = centre + body.radius * rest;
  limb.radius = shape.radius;
  const auto [u, w] = perpendiculars(rest);
  const Vec3 upper_dir = normalized(rest + std::tan(pose.swing_u) * u + std::tan(pose.swing_w) * w);
  limb.elbow = limb.attachment + shape.upper * upper_dir;
  const Vec3 towards = slot.bend_towards - dot(slot.bend_towards, upper_dir) * upper_dir;
  const Vec3 b = normalized(towards);
  const Vec3 bend_dir = std::cos(pose.bend_twist) * b + std::sin(pose.bend_twist) * cross(upper_dir, b);
  const Vec3 lower_dir = std::cos(pose.bend) * upper_dir + std::sin(pose.bend) * bend_dir;
  limb.end = limb.elbow + shape.lower * lower_dir;
  limb.tip = limb.end + shape.radius * lower_dir;
  limb.length = shape.upper + shape.lower + shape.radius;
  return limb;
}

/// The part of a limb that must keep clear of other limbs: all of it but
/// the first two radii of the upper segment, where limbs that sit side by side
/// on the body share its surface anyway.
std::array<std::pair<Vec3, Vec3>, 2> free_segments(const Limb& limb) {
  const Vec3 upper = limb.elbow - limb.attachment;
  const double skip = std::min(2.0 * limb.radius / norm(upper), 0.5);
  return {{{limb.attachment + skip * upper, limb.elbow}, {limb.elbow, limb.end}}};
}

/// True when `limb` cannot fold back to the body or touch a limb in `others`
/// with gaps that the smooth-min blends (one radius wide) cannot bridge, so
/// that the union keeps genus 0:
/// - the elbow is out of the body by more than the limb radius;
/// - the lower segment never comes nearer the body axis than the elbow does
///   (or than body radius + 2 limb radii, if that is nearer);
/// - attachments do not overlap, and away from the body the limbs stay a
///   radius and a half apart.
bool limb_is_clear(const Capsule& body, const Limb& limb, const std::vector<Limb>& others) {
  const double elbow_clearance = distance_to_segment(limb.elbow, body.a, body.b);
  if (elbow_clearance < body.radius + limb.radius) return false;
  const double lower_clearance = segment_distance(limb.elbow, limb.end, body.a, body.b);
  if (lower_clearance < std::min(elbow_clearance, body.radius + 2.0 * limb.radius) - 1e-9) return false;
  const auto mine = free_segments(limb);
  for (const Limb& other : others) {
    const double wider = std::max(limb.radius, other.radius);
    if (norm(limb.attachment - other.attachment) < limb.radius + other.radius + 0.5 * wider) return false;
    const double gap = limb.radius + other.radius + 1.5 * wider;
    for (const auto& [p0, p1] : mine)
      for (const auto& [q0, q1] : free_segments(other))
        if (segment_distance(p0, p1, q0, q1) < gap) return false;
  }
  return true;
}

/// Limbs of a creature: each limb's joint angles are drawn from (species,
/// pose, seed, limb, attempt); a limb that stays in the way of the ones before
/// it after a few attempts falls back to its rest pose, and if even that
/// collides the whole creature takes its rest pose (always clear: checked by
/// the tests for every species and limb count).
std::vector<Limb> creature_limbs(const Capsule& body, const std::vector<LimbShape>& shapes, const ShapeOptions& o) {
  constexpr int attempts = 24;
  std::vector<Limb> limbs;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < attempts && !placed; ++attempt) {
      SplitMix64 rng(mixed({0x706f7365ULL, static_cast<std::uint64_t>(o.species),
                            static_cast<std::uint64_t>(static_cast<std::int64_t>(o.pose)), o.seed, i,
                            static_cast<std::uint64_t>(attempt)}));
      const Limb limb = posed_limb(body, slots[i], shapes[i], drawn_pose(rng));
      if (limb_is_clear(body, limb, limbs)) {
        limbs.push_back(limb);
        placed = true;
      }
    }
    if (!placed) {
      const Limb rest = posed_limb(body, slots[i], shapes[i], LimbPose{});
      if (!limb_is_clear(body, rest, limbs)) {
        std::vector<Limb> all_rest;
        for (std::size_t j = 0; j < shapes.size(); ++j)
          all_rest.push_back(posed_limb(body, slots[j], shapes[j], LimbPose{}));
        return all_rest;
      }
      limbs.push_back(rest);
    }
  }
  return limbs;
}

/// Adds the surface point nearest `near` (Newton projection, which converges
/// because the field is close to a distance function).
void add_seed(std::vector<Vec3>& seeds, const ShapeField& field, const Vec3& near) {
  seeds.push_back(projected_to_surface(field, near));
}

ShapeSpec plain_spec(ShapeKind kind) {
  ShapeSpec spec;
  ShapeField& f = spec.field;
  f.kind = kind;
  switch (kind) {
    case ShapeKind::sphere:
    case ShapeKind::ellipsoid: {
      f.semi_axes = kind == ShapeKind::sphere ? std::array<double, 3>{1.0, 1.0, 1.0}
                                              : std::array<double, 3>{1.6, 1.0, 0.6};
      spec.inside_point = {0.0, 0.0, 0.0};
      spec.bounding_radius = f.semi_axes[0] + 0.5;
      spec.finest_feature = f.semi_axes[2];
      for (int axis = 0; axis < 3; ++axis)
        for (const double sign : {1.0, -1.0}) {
          Vec3 p{0.0, 0.0, 0.0};
          p[axis] = sign * f.semi_axes[axis];
          spec.tips.push_back(p);
        }
      spec.surface_seeds = spec.tips;
      spec.genus = 0;
      break;
    }
    case ShapeKind::torus: {
      f.major_radius = 1.0;
      f.minor_radius = 0.4;
      const double outer = f.major_radius + f.minor_radius;
      spec.inside_point = {f.major_radius, 0.0, 0.0};
      spec.bounding_radius = 2.0 * f.major_radius + f.minor_radius + 0.5;
      spec.finest_feature = f.minor_radius;
      spec.tips = {{outer, 0, 0}, {-outer, 0, 0}, {0, outer, 0}, {0, -outer, 0},
                   {f.major_radius, 0, f.minor_radius}, {f.major_radius, 0, -f.minor_radius}};
      spec.genus = 1;
      break;
    }
    case ShapeKind::double_torus: {
      f.major_radius = 1.0;
      f.minor_radius = 0.4;
      f.torus_offset = 1.2;
      f.bridge_blend = 0.15;
      const double outer = f.major_radius + f.minor_radius;
      // The two tube circles pass 0.2 either side of the origin, so the
      // origin is inside the bridge.
      spec.inside_point = {0.0, 0.0, 0.0};
      spec.bounding_radius = f.torus_offset + outer + 0.5;
      spec.finest_feature = f.minor_radius;
      spec.tips = {{f.torus_offset + outer, 0, 0}, {-f.torus_offset - outer, 0, 0},
                   {f.torus_offset, outer, 0},     {f.torus_offset, -outer, 0},
                   {-f.torus_offset, outer, 0},    {-f.torus_offset, -outer, 0}};
      spec.genus = 2;
      break;
    }
    case ShapeKind::creature: assert(false); break;
  }
  spec.tip_limbs.assign(spec.tips.size(), -1);
  if (kind == ShapeKind::torus || kind == ShapeKind::double_torus) {
    // Rings of seeds around each tube so that the mesher starts on all of it.
    const std::vector<double> centres =
        kind == ShapeKind::torus ? std::vector<double>{0.0} : std::vector<double>{-f.torus_offset, f.torus_offset};
    for (const double cx : centres)
      for (int i = 0; i < 12; ++i) {
        const double t = 2.0 * std::numbers::pi * i / 12.0;
        for (int j = 0; j < 6; ++j) {
          const double s = 2.0 * std::numbers::pi * j / 6.0;
          const double ring = f.major_radius + f.minor_radius * std::cos(s);
          add_seed(spec.surface_seeds, f, {cx + ring * std::cos(t), ring * std::sin(t), f.minor_radius * std::sin(s)});
        }
      }
  }
  return spec;
}

ShapeSpec creature_spec(const ShapeOptions& o) {
  const Species& sp = species_table[static_cast<std::size_t>(o.species)];
  ShapeSpec spec;
  ShapeField& f = spec.field;
  f.kind = ShapeKind::creature;
  f.body = Capsule{{-sp.body_half_length, 0, 0}, {sp.body_half_length, 0, 0}, sp.body_radius};

  // Lengths and radii depend on (species, seed) only, never on the pose, so
  // that poses of one species are the same creature deformed.
  std::vector<LimbShape> shapes;
  for (int i = 0; i < o.limbs; ++i) {
    SplitMix64 rng(mixed({0x6c696d62ULL, static_cast<std::uint64_t>(o.species), o.seed, static_cast<std::uint64_t>(i)}));
    const Slot& slot = slots[static_cast<std::size_t>(i)];
    const double axis = sp.limb_scale * slot.length_factor * rng.uniform(0.96, 1.04);
    LimbShape shape;
    shape.radius = sp.limb_radius * slot.radius_factor * rng.uniform(0.96, 1.04);
    shape.upper = axis * sp.upper_fraction;
    shape.lower = axis - shape.upper;
    shapes.push_back(shape);
  }
  f.limbs = creature_limbs(f.body, shapes, o);

  spec.inside_point = {0.0, 0.0, 0.0};
  double reach = sp.body_half_length + sp.body_radius;
  double finest = sp.body_radius;
  for (const Limb& limb : f.limbs) {
    reach = std::max({reach, norm(limb.tip), norm(limb.elbow) + limb.radius});
    finest = std::min(finest, limb.radius);
  }
  spec.bounding_radius = reach + 0.5;
  spec.finest_feature = finest;
  spec.genus = 0;

  for (std::size_t i = 0; i < f.limbs.size(); ++i) {
    const Limb& limb = f.limbs[i];
    spec.tips.push_back(limb.tip);
    spec.tip_limbs.push_back(static_cast<int>(i));
    spec.junctions.push_back(limb.attachment);
  }

  const double half = sp.body_half_length;
  for (int i = 0; i <= 4; ++i) {
    const double x = -half + half * 0.5 * i;
    for (int j = 0; j < 8; ++j) {
      const double a = 2.0 * std::numbers::pi * j / 8.0;
      add_seed(spec.surface_seeds, f, {x, sp.body_radius * std::cos(a), sp.body_radius * std::sin(a)});
    }
  }
  add_seed(spec.surface_seeds, f, {half + sp.body_radius, 0, 0});
  add_seed(spec.surface_seeds, f, {-half - sp.body_radius, 0, 0});
  for (const Limb& limb : f.limbs) {
    spec.surface_seeds.push_back(limb.tip);
    for (const auto& [p0, p1] : {std::pair{limb.attachment, limb.elbow}, std::pair{limb.elbow, limb.end}}) {
      const auto [u, w] = perpendiculars(normalized(p1 - p0));
      for (const double t : {0.3, 0.6, 0.9})
        for (const Vec3& side : {u, w, -1.0 * u, -1.0 * w})
          add_seed(spec.surface_seeds, f, p0 + t * (p1 - p0) + limb.radius * side);
    }
  }
  return spec;
}

}  // namespace

double ShapeField::value(const Vec3& p) const {
  switch (kind) {
    case ShapeKind::sphere:
    case ShapeKind::ellipsoid: return ellipsoid_value(p, semi_axes);
    case ShapeKind::torus: return torus_value(p, {0, 0, 0}, major_radius, minor_radius);
    case ShapeKind::double_torus:
      return smooth_min(torus_value(p, {-torus_offset, 0, 0}, major_radius, minor_radius),
                        torus_value(p, {torus_offset, 0, 0}, major_radius, minor_radius), bridge_blend);
    case ShapeKind::creature: {
      double v = body_value(p);
      for (std::size_t i = 0; i < limbs.size(); ++i) v = smooth_min(v, limb_value(i, p), junction_blend_fraction * limbs[i].radius);
      return v;
    }
  }
  return 0.0;
}

double ShapeField::body_value(const Vec3& p) const { return capsule_value(p, body); }

double ShapeField::limb_value(std::size_t i, const Vec3& p) const {
  const Limb& limb = limbs[i];
  const double upper = capsule_value(p, {limb.attachment, limb.elbow, limb.radius});
  const double lower = capsule_value(p, {limb.elbow, limb.end, limb.radius});
  return smooth_min(upper, lower, elbow_blend_fraction * limb.radius);
}

Vec3 projected_to_surface(const ShapeField& field, const Vec3& start) {
  constexpr double h = 1e-6;
  Vec3 p = start;
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double v = field.value(p);
    if (std::abs(v) < 1e-10) break;
    Vec3 g{};
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 plus = p;
      Vec3 minus = p;
      plus[axis] += h;
      minus[axis] -= h;
      g[axis] = (field.value(plus) - field.value(minus)) / (2.0 * h);
    }
    const double g2 = dot(g, g);
    if (g2 < 1e-12) break;
    p = p - (v / g2) * g;
  }
  return p;
}

Expected<ShapeSpec> shape_spec(const ShapeOptions& options) {
  if (options.target_vertices < 500 || options.target_vertices > 2'000'000)
    return make_error(ErrorCode::bad_parameter, "target vertex count " + std::to_string(options.target_vertices) +
                                                    " is outside 500..2000000");
  if (options.kind != ShapeKind::creature) return plain_spec(options.kind);
  if (options.limbs < 1 || options.limbs > 8)
    return make_error(ErrorCode::bad_parameter,
                      "a creature has 1..8 limbs, not " + std::to_string(options.limbs));
  if (options.species < 0 || options.species >= creature_species_count)
    return make_error(ErrorCode::bad_parameter, "unknown species " + std::to_string(options.species) + " (use 0.." +
                                                    std::to_string(creature_species_count - 1) + ")");
  return creature_spec(options);
}

}  // namespace detail
}  // namespace topomatch
