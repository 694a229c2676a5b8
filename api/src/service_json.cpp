#include "service_json.hpp"

#include "topomatch/api/json_descriptor.hpp"
#include "topomatch/api/json_match.hpp"
#include "topomatch/api/json_mesh_report.hpp"
#include "topomatch/api/json_model_summary.hpp"

namespace topomatch::api {

namespace {
using json = nlohmann::json;

json label_json(const std::optional<std::string>& label) { return label ? json(*label) : json(nullptr); }

json position_json(const std::array<double, 3>& p) { return json::array({p[0], p[1], p[2]}); }

json report_json(const MeshReport& report) { return json(report); }

/// What ingest recorded, as a client may see it. Older builds recorded a
/// command-line ingest's absolute path as "source": a client learns nothing
/// from it but the server's directory layout, so only the file name is shown.
json public_metadata(json metadata) {
  if (!metadata.is_object() || !metadata.contains("source") || !metadata["source"].is_string()) return metadata;
  const std::string source = metadata["source"];
  if (source == "http" || source == "cli") return metadata;
  const auto slash = source.find_last_of('/');
  metadata["source"] = "cli";
  if (!metadata.contains("path")) metadata["path"] = slash == std::string::npos ? source : source.substr(slash + 1);
  return metadata;
}

}  // namespace

json model_json(const storage::ModelRecord& record, const Descriptor& descriptor, const SpectralDescriptor* spectral) {
  json body = summary_json(record);
  json metadata = json::parse(record.metadata, nullptr, false);
  body["metadata"] = metadata.is_discarded() ? json(record.metadata) : public_metadata(std::move(metadata));
  body["mesh"] = report_json(record.report);
  body["maxima"] = descriptor.count(PointKind::maximum);
  body["saddles"] = descriptor.count(PointKind::saddle);
  body["points"] = points_json(descriptor, spectral);
  return body;
}

json hit_json(const index::SnapshotHit& hit, Method method) {
  json j = scores_json(method, hit.score, hit.terms, hit.direct, hit.affine);
  j["id"] = hit.id;
  j["name"] = hit.name;
  j["label"] = label_json(hit.label);
  if (method == Method::spectral) {
    json via = json::array();
    for (const index::ViaModel& v : hit.via) via.push_back({{"id", v.id}, {"name", v.name}});
    j["via"] = std::move(via);
  }
  return j;
}

json query_summary_json(const Analysis& analysis) {
  return json{{"mesh", report_json(analysis.report)},
              {"maxima", analysis.topo.count(PointKind::maximum)},
              {"saddles", analysis.topo.count(PointKind::saddle)},
              {"read_ms", analysis.read_ms},
              {"extraction_ms", analysis.total_ms}};
}

json points_json(const Descriptor& descriptor, const SpectralDescriptor* spectral) {
  return descriptor_json(descriptor, spectral).at("points");
}

json pairs_json(const std::vector<PointMatch>& matched, const Descriptor* query, const Descriptor& model) {
  json pairs = point_pairs_json(matched);
  for (std::size_t i = 0; i < pairs.size() && i < matched.size(); ++i) {
    const auto& pair = matched[i];
    if (query && pair.a < query->points.size()) pairs[i]["query_position"] = position_json(query->points[pair.a].position);
    if (pair.b < model.points.size()) pairs[i]["model_position"] = position_json(model.points[pair.b].position);
  }
  return pairs;
}

json analysis_json(const Analysis& analysis) {
  json descriptor = descriptor_json(analysis.topo, analysis.spectral ? &*analysis.spectral : nullptr);
  descriptor.erase("mesh");  // answered once, at the top level, as in a search's query
  json body{{"mesh", report_json(analysis.report)},
            {"descriptor", std::move(descriptor)},
            {"read_ms", analysis.read_ms},
            {"extraction_ms", analysis.total_ms}};
  body["shapedna"] = analysis.shapedna ? json(analysis.shapedna->eigenvalues) : json(nullptr);
  body["d2"] = analysis.d2 ? json(analysis.d2->histogram) : json(nullptr);
  return body;
}

}  // namespace topomatch::api
