// The JSON form of a descriptor, shared by `describe --json` and the HTTP
// answers so that every surface names the fields the same way.
#pragma once

#include "topomatch/model/descriptor.hpp"
#include "topomatch/model/spectral_descriptor.hpp"

#include <nlohmann/json_fwd.hpp>

namespace topomatch {

/// {"kind": "maximum"|"saddle", "vertex", "position": [x,y,z], "g_norm",
/// "curvature": [bands numbers]}.
void to_json(nlohmann::json& j, const TopoPoint& point);

/// {"depth_first_check", "bands", "g_sum": "approximate"|"exact",
/// "min_branch_length", "min_branch_area"}.
void to_json(nlohmann::json& j, const DescriptorOptions& options);

/// {"format_version", "mesh": MeshReport, "options", "diameter", "g_min",
/// "g_max", "g_evaluations", "counts": {"maximum", "saddle"}, "points": [..],
/// "timings_ms": {stage: ms, ...}}.
void to_json(nlohmann::json& j, const Descriptor& descriptor);

/// {"coarse_vertices", "eigenpairs", "point_radius"}.
void to_json(nlohmann::json& j, const SpectralOptions& options);

/// {"format_version", "options", "coarse_vertices", "zero_modes",
/// "eigenvalues": [..], "hks_distribution": {"times": [3], "quantiles": [[16] x 3]},
/// "point_hks_times": [9]}; the per-point signatures go with the points
/// (descriptor_json).
void to_json(nlohmann::json& j, const SpectralDescriptor& descriptor);

/// {"format_version", "eigenvalues": [..]}.
void to_json(nlohmann::json& j, const ShapeDnaDescriptor& descriptor);

/// The Descriptor as above and, with a spectral descriptor made with its
/// points, each point's "hks" (the 9 log-HKS values of its ball) and the
/// spectral descriptor under "spectral": what `describe --json` and the
/// describe endpoint show.
nlohmann::json descriptor_json(const Descriptor& topo, const SpectralDescriptor* spectral);

}  // namespace topomatch
