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
                     {"min_branch_length", o.min_branch_length},
                     {"min_branch_area", o.min_branch_area}};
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

void to_json(nlohmann::json& j, const SpectralOptions& o) {
  j = nlohmann::json{{"coarse_vertices", o.coarse_vertices}, {"eigenpairs", o.eigenpairs}, {"point_radius", o.point_radius}};
}

namespace {

/// `v` as `count` arrays of `width` values (the last ones short or empty
/// where `v` is).
nlohmann::json rows(const std::vector<float>& v, std::size_t count, std::size_t width) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t r = 0; r < count; ++r) {
    const auto first = v.begin() + static_cast<std::ptrdiff_t>(std::min(r * width, v.size()));
    const auto last = v.begin() + static_cast<std::ptrdiff_t>(std::min((r + 1) * width, v.size()));
    out.push_back(std::vector<float>(first, last));
  }
  return out;
}

/// The quantiles of each of hks_distribution_times, one array per time.
nlohmann::json quantiles_by_time(const std::vector<float>& distribution) {
  return rows(distribution, hks_distribution_times.size(), hks_quantiles);
}

}  // namespace

void to_json(nlohmann::json& j, const SpectralDescriptor& d) {
  // null where the mesh has no affine copy (it encloses no volume).
  nlohmann::json affine = nullptr;
  if (!d.affine_eigenvalues.empty())
    affine = {{"vertices", affine_vertices},
              {"eigenvalues", d.affine_eigenvalues},
              {"hks_distribution",
               {{"times", hks_distribution_times}, {"quantiles", quantiles_by_time(d.affine_hks_distribution)}}}};
  j = nlohmann::json{{"format_version", d.format_version},
                     {"options", d.options},
                     {"coarse_vertices", d.coarse_vertices},
                     {"zero_modes", d.zero_modes},
                     {"eigenvalues", d.eigenvalues},
                     {"hks_distribution", {{"times", hks_distribution_times}, {"quantiles", quantiles_by_time(d.hks_distribution)}}},
                     {"point_hks_times", point_hks_times},
                     {"affine", std::move(affine)}};
  // The shape term, shell by shell (null for a descriptor older than it).
  nlohmann::json shape = nullptr;
  if (d.shape_harmonics.size() == shape_harmonic_floats)
    shape = {{"shells", shape_shells}, {"degrees", shape_bands}, {"energies", rows(d.shape_harmonics, shape_shells, shape_bands)}};
  j["shape_harmonics"] = std::move(shape);
  // Its light field, view by view (null before format 5).
  nlohmann::json field = nullptr;
  if (d.light_field.size() == light_field_floats)
    field = {{"views", light_field_views}, {"pixels", light_field_pixels}, {"order", light_field_order},
             {"moments", rows(d.light_field, light_field_views, light_field_moments)}};
  j["light_field"] = std::move(field);
}

void to_json(nlohmann::json& j, const ShapeDnaDescriptor& d) {
  j = nlohmann::json{{"format_version", d.format_version}, {"eigenvalues", d.eigenvalues}};
}

nlohmann::json descriptor_json(const Descriptor& topo, const SpectralDescriptor* spectral) {
  nlohmann::json j = topo;
  if (spectral && spectral->point_hks.size() == topo.points.size()) {
    auto& points = j["points"];
    for (std::size_t i = 0; i < topo.points.size(); ++i) points[i]["hks"] = spectral->point_hks[i];
    j["spectral"] = *spectral;
  }
  return j;
}

}  // namespace topomatch
