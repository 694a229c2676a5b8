// The extrinsic term of the spectral method: rotation-invariant spherical
// harmonic energies of the surface's Gaussian distance field, after Kazhdan,
// Funkhouser and Rusinkiewicz, "Rotation invariant spherical harmonic
// representation of 3D shape descriptors" (SGP 2003). docs/method.md,
// "The shape term", says why the default method has one.
#pragma once

#include "topomatch/model/spectral_descriptor.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

#include <vector>

namespace topomatch {

/// shape_shells x shape_bands floats, shell-major: for each sphere of radius
/// (s + 1/2) / shape_shells x shape_extent_rms x r_rms about the surface's area centroid
/// (r_rms the surface's root-mean-square distance from it), the norm of each
/// degree l < shape_bands of the spherical harmonic expansion of
/// exp(-d^2 / (2 sigma^2)) on that sphere, d the distance to the surface in a
/// voxel grid of shape_grid cells a side spanning the largest sphere's cube,
/// sigma = shape_sigma_voxels cells. Invariant under rotation, reflection,
/// translation and uniform scale, up to the grid's sampling. Empty where the
/// mesh has no triangle of positive area.
std::vector<float> shape_harmonics(const Mesh& mesh);

}  // namespace topomatch
