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

/// The quantiles of each of hks_distribution_times, one array per time.
nlohmann::json quantiles_by_time(const std::vector<float>& distribution) {
  nlohmann::json quantiles = nlohmann::json::array();
  for (std::size_t t = 0; t < hks_distribution_times.size(); ++t) {
    const auto first = distribution.begin() + static_cast<std::ptrdiff_t>(std::min(t * hks_quantiles, distribution.size()));
    const auto last = distribution.begin() +
                      static_cast<std::ptrdiff_t>(std::min((t + 1) * hks_quantiles, distribution.size()));
    quantiles.push_back(std::vector<float>(first, last));
  }
  return quantiles;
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
  if (d.shape_harmonics.size() == shape_harmonic_floats) {
    std::vector<std::vector<float>> shells;
    for (std::size_t s = 0; s < shape_shells; ++s)
      shells.emplace_back(d.shape_harmonics.begin() + static_cast<std::ptrdiff_t>(s * shape_bands),
                          d.shape_harmonics.begin() + static_cast<std::ptrdiff_t>((s + 1) * shape_bands));
    shape = {{"shells", shape_shells}, {"degrees", shape_bands}, {"energies", std::move(shells)}};
  }
  j["shape_harmonics"] = std::move(shape);
  // Its light field, view by view (null before format 5).
  nlohmann::json field = nullptr;
  if (d.light_field.size() == light_field_floats) {
    std::vector<std::vector<float>> views;
    for (std::size_t v = 0; v < light_field_views; ++v)
      views.emplace_back(d.light_field.begin() + static_cast<std::ptrdiff_t>(v * light_field_moments),
                         d.light_field.begin() + static_cast<std::ptrdiff_t>((v + 1) * light_field_moments));
    field = {{"views", light_field_views}, {"pixels", light_field_pixels}, {"order", light_field_order},
             {"moments", std::move(views)}};
  }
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
