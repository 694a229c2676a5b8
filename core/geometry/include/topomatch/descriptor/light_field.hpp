// The shape term's second view of a model: the Zernike moments of its
// silhouettes from the 13 directions of model/light_field.hpp in its
// principal frame (after Chen et al.'s Light Field Descriptor, Eurographics
// 2003). docs/method.md, "The shape term", says why the default method has it.
#pragma once

#include "topomatch/mesh/mesh_fwd.hpp"
#include "topomatch/model/light_field.hpp"

#include <vector>

namespace topomatch {

/// light_field_floats floats, view-major: for each of light_field_directions()
/// in the surface's principal frame (the eigenvectors of its second moment
/// about its area centroid, largest first), the magnitudes |A_nm| of the
/// Zernike moments (order <= light_field_order) of the mesh's orthographic
/// silhouette along it, rasterised at light_field_pixels a side, the unit
/// disk the sphere about the centroid through the farthest vertex. Each
/// view's features are unchanged by a turn or mirror of its image; the frame
/// is fixed up to its axes' signs and (where two moments are close) order,
/// which permute the views as the cube's rotations do. So the whole is
/// invariant under translation, scale, rotation and reflection up to such a
/// permutation (light_field_distance takes the least). Empty where the mesh
/// has no triangle of positive area.
std::vector<float> light_field(const Mesh& mesh);

}  // namespace topomatch
