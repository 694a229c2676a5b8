// Internal to core: the implicit functions behind the generated shapes and
// what is known about them by construction (feature points, genus). No CGAL
// here, so that only shapes.cpp instantiates the meshing templates.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/shapes/shape_options.hpp"

#include <array>
#include <vector>

namespace topomatch::detail {

using Vec3 = std::array<double, 3>;

/// A capsule: every point within `radius` of the segment [a, b].
struct Capsule {
  Vec3 a{};
  Vec3 b{};
  double radius = 0.0;
};

/// One creature limb: two capsules (upper and lower segment) hinged at the
/// elbow, attached to the body at `attachment`.
struct Limb {
  Vec3 attachment{};     ///< where the limb axis leaves the body surface (the junction)
  Vec3 elbow{};          ///< the joint between the two segments
  Vec3 end{};            ///< far end of the lower segment's axis
  Vec3 tip{};            ///< end pushed out by the radius along the lower segment: on the surface
  double radius = 0.0;   ///< tube radius, model units
  double length = 0.0;   ///< along the axis from attachment to tip (upper + lower + radius)
};

/// A signed distance-like field: negative inside, positive outside, gradient
/// of length about 1 near the surface (exact for spheres, tori and capsules;
/// the smooth unions and the ellipsoid are close to it).
class ShapeField {
public:
  /// Field value at p (model units).
  double value(const Vec3& p) const;
  /// Creatures: the body capsule's own field at p, before any blend.
  double body_value(const Vec3& p) const;
  /// Creatures: limb `i`'s own field (its two segments blended at the
  /// elbow) at p, before the blend with the body.
  double limb_value(std::size_t i, const Vec3& p) const;

  ShapeKind kind = ShapeKind::sphere;
  // Plain shapes.
  std::array<double, 3> semi_axes{1.0, 1.0, 1.0};  ///< sphere/ellipsoid
  double major_radius = 1.0;                        ///< torus tube centre circle
  double minor_radius = 0.4;                        ///< torus tube
  double torus_offset = 0.0;                        ///< double torus: centres at +-offset on x
  double bridge_blend = 0.0;                        ///< double torus: smooth-min radius where the tubes meet
  // Creatures.
  Capsule body;
  std::vector<Limb> limbs;
  double elbow_blend_fraction = 0.5;  ///< elbow smooth-min radius, in limb radii
  double junction_blend_fraction = 1.0;  ///< body/limb smooth-min radius, in limb radii
};

/// The field plus everything the mesher and the ground truth need.
struct ShapeSpec {
  ShapeField field;
  Vec3 inside_point{};       ///< field < 0 here: centre of the mesher's bounding sphere
  double bounding_radius = 0.0;  ///< a sphere of this radius about inside_point encloses the shape
  double finest_feature = 0.0;   ///< smallest tube radius (mesh resolution must resolve it)
  std::vector<Vec3> surface_seeds;  ///< points on the surface spread over every part
  std::vector<Vec3> tips;           ///< truth tip positions
  std::vector<int> tip_limbs;       ///< limb index per tip (-1 for plain-shape extremes)
  std::vector<Vec3> junctions;      ///< truth junction positions (creatures)
  int genus = 0;
};

/// Number of creature species (limb length/thickness families).
inline constexpr int creature_species_count = 6;

/// The shape that `options` names, not yet meshed. Errors: bad_parameter for
/// limbs outside 1..8, an unknown species, target_vertices outside
/// [500, 2'000'000].
Expected<ShapeSpec> shape_spec(const ShapeOptions& options);

/// Moves p onto the zero set of `field` by a few Newton steps along the
/// numerical gradient; p itself when the gradient vanishes.
Vec3 projected_to_surface(const ShapeField& field, const Vec3& p);

}  // namespace topomatch::detail
