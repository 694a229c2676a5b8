// A triangulation known by its edge lengths alone: what the cotangent
// Laplacian needs, and where edges can be flipped to the intrinsic Delaunay
// triangulation without moving a vertex (Sharp & Crane 2020, "A Laplacian for
// nonmanifold triangle meshes", and Fisher et al. 2006).
#pragma once

#include "topomatch/spectral/canonical_mesh.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

/// Faces as vertex triples; halfedge 3f + c runs from faces[f][c] to
/// faces[f][(c + 1) % 3] and has the length lengths[3f + c] (twins agree).
struct IntrinsicTriangulation {
  std::size_t vertex_count = 0;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<double> lengths;    ///< per halfedge
  std::vector<std::int64_t> twin;  ///< per halfedge: the opposite halfedge, -1 on the boundary
  std::size_t flips = 0;          ///< edges flipped by intrinsic_delaunay()

  /// Total area (Heron's formula on the lengths).
  double area() const;
};

struct IntrinsicOptions {
  /// Intrinsic mollification: every length grows by the least amount that
  /// makes each triangle inequality hold with a margin of this fraction of
  /// the mean edge length, so that zero-area and needle faces get finite
  /// cotangents. 0: lengths as they are.
  double mollify = 1e-5;
  /// Flip edges until the triangulation is intrinsically Delaunay (every
  /// interior edge's two opposite angles sum to at most pi), which makes
  /// every cotangent weight non-negative.
  bool delaunay = true;
};

/// The intrinsic triangulation of `mesh`'s triangles, with the lengths of
/// its positions, mollified and, unless options say otherwise, flipped to
/// Delaunay. Vertex indices are the mesh's. An edge with more than two
/// triangles (not from read_mesh, but a simplifier may make one) keeps its
/// first two as neighbours and counts as boundary for the rest. Never fails:
/// no triangles give no faces.
IntrinsicTriangulation intrinsic_triangulation(const CanonicalMesh& mesh, const IntrinsicOptions& options = {});

}  // namespace topomatch
