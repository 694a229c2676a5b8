// Descriptor extraction (paper section 3): topological points from the Level
// Set Diagram sweep with the depth-first check, then G_norm and V(t) per point.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/base/error.hpp"
#include "topomatch/base/execution.hpp"
#include "topomatch/mesh/mesh_fwd.hpp"

namespace topomatch {

/// The descriptor of a mesh from read_mesh (closed or bounded, one component).
/// `report` is copied into the result. Error descriptor_failed when the mesh
/// has no usable geodesic structure (for example fewer than 4 vertices).
/// `execution.threads` share out the per-point distance fields; 0 means one
/// thread below 20k vertices (where a second costs more than it saves), else
/// every core up to 8. With `execution.budget`, budget_exceeded once it is
/// used up (checked after each stage and between points).
Expected<Descriptor> describe(const Mesh& mesh, const MeshReport& report, const DescriptorOptions& options = {},
                              const Execution& execution = {});

}  // namespace topomatch
