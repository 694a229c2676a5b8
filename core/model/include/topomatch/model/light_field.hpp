// The layout of the shape term's second half, the light field (after Chen,
// Tian, Shen and Ouhyoung, "On visual similarity based 3D model retrieval",
// Eurographics 2003): the model's silhouettes from 13 directions of its
// principal frame, each described by Zernike moment magnitudes. The principal
// frame fixes the model's orientation up to the order and signs of its axes;
// the 13 directions (the 3 axes, the 4 diagonals of the cube they span and
// the 6 diagonals of its faces, one of each opposite pair) are what the cube's
// 24 rotations permute among themselves, so comparing two light fields takes
// the least sum over those 24 permutations (match/spectral_similarity.hpp,
// light_field_distance) and no orientation of either model changes it.
// Opposite directions see mirrored silhouettes, whose moment magnitudes are
// the same.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace topomatch {

inline constexpr std::size_t light_field_views = 13;
/// Silhouette images are light_field_pixels a side, the unit disk spanning
/// the model's largest distance from its area centroid.
inline constexpr std::size_t light_field_pixels = 64;
/// Zernike moments up to this order: the (n, m) with 0 <= m <= n, n - m even.
inline constexpr std::size_t light_field_order = 10;
inline constexpr std::size_t light_field_moments = (light_field_order / 2 + 1) * (light_field_order / 2 + 1) +
                                                   (light_field_order % 2 == 0 ? 0 : light_field_order / 2 + 1);
inline constexpr std::size_t light_field_floats = light_field_views * light_field_moments;
static_assert(light_field_moments == 36);

using Direction = std::array<double, 3>;

/// The 13 view directions as unit vectors in the principal frame (first axis
/// the largest second moment): views 0-2 the axes, 3-6 the cube's diagonals,
/// 7-12 its faces' diagonals. A rotation of the cube takes each group to
/// itself.
inline const std::array<Direction, light_field_views>& light_field_directions() {
  static const auto directions = [] {
    std::array<Direction, light_field_views> d{};
    std::size_t n = 0;
    auto add = [&](double x, double y, double z) {
      const double length = std::sqrt(x * x + y * y + z * z);
      d[n++] = {x / length, y / length, z / length};
    };
    add(1, 0, 0);
    add(0, 1, 0);
    add(0, 0, 1);
    for (const double a : {-1.0, 1.0})
      for (const double b : {-1.0, 1.0}) add(a, b, 1);
    for (const double a : {-1.0, 1.0}) {
      add(1, a, 0);
      add(1, 0, a);
      add(0, 1, a);
    }
    return d;
  }();
  return directions;
}

}  // namespace topomatch
