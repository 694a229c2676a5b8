// Descriptor extraction (paper section 3): topological points from the Level
// Set Diagram sweep with the depth-first check, then G_norm and V(t) per point.
#pragma once

#include "topomatch/descriptor.hpp"
#include "topomatch/error.hpp"
#include "topomatch/mesh.hpp"

namespace topomatch {

/// The descriptor of a mesh from read_mesh (closed or bounded, one component).
/// `report` is copied into the result. Error descriptor_failed when the mesh
/// has no usable geodesic structure (for example fewer than 4 vertices).
Expected<Descriptor> describe(const Mesh& mesh, const MeshReport& report, const DescriptorOptions& options = {});

}  // namespace topomatch
