#include "topomatch/api/json_descriptor.hpp"

#include "topomatch/api/json_mesh_report.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace topomatch {

void to_json(nlohmann::json& j, const TopoPoint& point) {
  j = nlohmann::json{{"kind", std::string(to_string(point.kind))},
                     {"vertex", point.vertex},
                     {"position", point.position},
                     {"g_norm", point.g_norm},
                     {"curvature", point.curvature}};
}

void to_json(nlohmann::json& j, const DescriptorOptions& o) {
  j = nlohmann::json{{"depth_first_check", o.depth_first_check},
                     {"bands", o.bands},
                     {"g_sum", o.g_sum == GSumMode::exact ? "exact" : "approximate"},
                     {"threads", o.threads},
                     {"min_branch_length", o.min_branch_length},
                     {"min_branch_area", o.min_branch_area}};
}

void from_json(const nlohmann::json& j, DescriptorOptions& o) {
  if (j.contains("depth_first_check")) j.at("depth_first_check").get_to(o.depth_first_check);
  if (j.contains("bands")) j.at("bands").get_to(o.bands);
  if (j.contains("threads")) j.at("threads").get_to(o.threads);
  if (j.contains("min_branch_length")) j.at("min_branch_length").get_to(o.min_branch_length);
  if (j.contains("min_branch_area")) j.at("min_branch_area").get_to(o.min_branch_area);
  if (j.contains("g_sum")) {
    const auto name = j.at("g_sum").get<std::string>();
    if (name == "exact") {
      o.g_sum = GSumMode::exact;
    } else if (name == "approximate") {
      o.g_sum = GSumMode::approximate;
    } else {
      throw nlohmann::json::other_error::create(501, "g_sum must be \"approximate\" or \"exact\"", &j);
    }
  }
}

void to_json(nlohmann::json& j, const Descriptor& d) {
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& t : d.timings) timings[t.stage] = t.ms;
  j = nlohmann::json{{"format_version", d.format_version},
                     {"mesh", d.mesh},
                     {"options", d.options},
                     {"diameter", d.diameter},
                     {"g_min", d.g_min},
                     {"g_max", d.g_max},
                     {"g_evaluations", d.g_evaluations},
                     {"counts", {{"maximum", d.count(PointKind::maximum)}, {"saddle", d.count(PointKind::saddle)}}},
                     {"points", d.points},
                     {"timings_ms", timings}};
}

}  // namespace topomatch
