// A mesh as arrays in a frame of its own (centred, on its principal axes, of
// unit area), optionally simplified: the input of the Laplace-Beltrami
// eigensolve. The frame makes the simplification, and so everything computed
// from it, the same for a rotated, moved or uniformly scaled copy.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace topomatch {

struct CanonicalMesh {
  std::vector<std::array<double, 3>> positions;         ///< in the canonical frame, total area about 1
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< outward as the mesh's faces
  std::vector<std::uint32_t> source;  ///< per vertex: its vertex index in the mesh it came from
  double scale = 1.0;                 ///< canonical length = scale x mesh length (1 / sqrt(mesh area))
};

/// `mesh` (a triangle mesh, garbage collected) in its canonical frame: the
/// area-weighted centroid at the origin (lumped vertex areas), the axes
/// those of the area-weighted vertex covariance in order of decreasing
/// variance, each pointing where the third moment along it is positive (a
/// right-handed frame), lengths divided by sqrt(area). With more vertices
/// than `max_vertices` it is simplified to about that many by
/// meshoptimizer's edge collapse (quadric error, vertices kept in place, the
/// Euler characteristic kept) on float positions; unreferenced vertices are
/// dropped. Errors: descriptor_failed (no face of positive area).
Expected<CanonicalMesh> canonical_mesh(const Mesh& mesh,
                                       std::size_t max_vertices = std::numeric_limits<std::size_t>::max());

/// `canonical` (from canonical_mesh) mapped by the linear map that makes the
/// second moments of the volume it encloses the identity, centred on that
/// volume's centroid, then simplified to about `max_vertices` vertices as
/// canonical_mesh does; `source` indexes into canonical's vertices. The
/// moments come from the signed tetrahedra of the faces, so for a closed
/// surface a stretched, sheared or rotated input gives the same copy up to
/// a rotation (the simplification aside); an open surface is whitened by
/// moments that depend on the origin (the canonical centre). Empty where the
/// faces enclose (nearly) no volume or the moments are degenerate: an open
/// sheet, a flat shape.
std::optional<CanonicalMesh> affine_normalised(const CanonicalMesh& canonical, std::size_t max_vertices);

}  // namespace topomatch
