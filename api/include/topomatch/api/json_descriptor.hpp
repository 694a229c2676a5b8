// The JSON form of a descriptor, shared by `describe --json` and the HTTP
// answers so that every surface names the fields the same way.
#pragma once

#include "topomatch/descriptor.hpp"

#include <nlohmann/json_fwd.hpp>

namespace topomatch {

/// {"kind": "maximum"|"saddle", "vertex", "position": [x,y,z], "g_norm",
/// "curvature": [bands numbers]}.
void to_json(nlohmann::json& j, const TopoPoint& point);

/// {"depth_first_check", "bands", "g_sum": "approximate"|"exact", "threads",
/// "min_branch_length", "min_branch_area"}.
void to_json(nlohmann::json& j, const DescriptorOptions& options);

/// Reads the fields above when present (others keep their defaults). Throws
/// nlohmann::json::exception on a wrong type or an unknown g_sum name; api
/// callers catch it and answer bad_parameter.
void from_json(const nlohmann::json& j, DescriptorOptions& options);

/// {"format_version", "mesh": MeshReport, "options", "diameter", "g_min",
/// "g_max", "g_evaluations", "counts": {"maximum", "saddle"}, "points": [..],
/// "timings_ms": {stage: ms, ...}}.
void to_json(nlohmann::json& j, const Descriptor& descriptor);

}  // namespace topomatch
