// Single-source geodesic distances on a mesh graph, behind one small interface
// so that the stages that need distances do not depend on how they are found.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace topomatch {

/// Distance of a vertex that no path reaches.
inline constexpr double unreachable = std::numeric_limits<double>::infinity();

/// Computes distances from one source vertex to every vertex. Implementations
/// are safe to call from several threads at once.
class DistanceSolver {
public:
  virtual ~DistanceSolver() = default;

  /// Writes into `out` (vertex_count() entries) the distance from `source` to
  /// each vertex, in mesh units; `unreachable` when no path exists; never NaN.
  virtual void distances(std::uint32_t source, std::span<double> out) const = 0;
  virtual std::size_t vertex_count() const noexcept = 0;

  /// Convenience overload returning a fresh vector.
  std::vector<double> distances(std::uint32_t source) const {
    std::vector<double> d(vertex_count());
    distances(source, d);
    return d;
  }
};

}  // namespace topomatch
