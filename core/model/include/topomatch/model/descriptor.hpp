// The topological-point descriptor of one mesh (paper section 3): plain value
// types, no CGAL. Stored by storage/, shown by api/, matched by similarity.hpp.
#pragma once

#include "topomatch/model/mesh_report.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch {

/// Local maximum points (LSD maxima and minima, protrusion tips, the sweep's
/// source) and saddle points (joints, handles). Section 3.1.
enum class PointKind : std::uint8_t { maximum = 0, saddle = 1 };

/// "maximum", "saddle".
constexpr std::string_view to_string(PointKind kind) noexcept {
  return kind == PointKind::saddle ? "saddle" : "maximum";
}

/// How min G and max G for G_norm are found (section 3.2.1).
enum class GSumMode : std::uint8_t {
  approximate = 0,  ///< the paper's search along the diameter path (< 20 evaluations of G)
  exact = 1,        ///< G at every vertex: for checking, small meshes only
};

struct DescriptorOptions {
  bool depth_first_check = true;           ///< false: plain LSD (no depth-first check), as in Table 3
  int bands = 20;                          ///< n, the dimension of the curvature vector V(t)
  GSumMode g_sum = GSumMode::approximate;
  /// Depth-first check (section 3.1): a protrusion beyond a saddle counts
  /// (case A) only when it reaches at least this fraction of the geodesic
  /// diameter beyond the saddle ...
  double min_branch_length = 0.05;
  /// ... and holds at least this fraction of the surface area. Smaller ones
  /// are folded into their neighbour with their maximum (cases B and C).
  double min_branch_area = 0.001;

  bool operator==(const DescriptorOptions&) const = default;
};

struct TopoPoint {
  PointKind kind = PointKind::maximum;
  std::uint32_t vertex = 0;               ///< vertex index in the cleaned mesh
  std::array<double, 3> position{};
  double g_norm = 0.0;                    ///< in [0, 1]
  std::vector<double> curvature;          ///< V(t), `bands` numbers (normalization: docs/method.md)
};

/// Wall time of one extraction stage, in milliseconds.
struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

struct Descriptor {
  /// Bumped whenever points, G_norm or V(t) would come out differently for the
  /// same mesh and options; storage reindexes descriptors of older versions.
  /// 2: local maximum points at the end of their protrusion
  /// (TipPlacement::apex) instead of where the waterfront closes.
  static constexpr std::uint32_t current_format_version = 3;

  std::uint32_t format_version = current_format_version;
  MeshReport mesh;
  DescriptorOptions options;
  std::vector<TopoPoint> points;
  double diameter = 0.0;            ///< geodesic length of the diameter path
  double g_min = 0.0, g_max = 0.0;  ///< the min and max of G used for G_norm
  int g_evaluations = 0;            ///< how many geodesic sums that took
  std::vector<StageTiming> timings;

  /// Points of that kind.
  std::size_t count(PointKind kind) const noexcept {
    std::size_t n = 0;
    for (const auto& p : points) n += p.kind == kind;
    return n;
  }
};

}  // namespace topomatch
