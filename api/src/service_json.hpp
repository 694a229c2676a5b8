// JSON bodies of the endpoints, composed from the per-type mappings of
// json_mesh_report, json_descriptor and json_match. Private to api/.
#pragma once

#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/api/json_hit.hpp"
#include "topomatch/api/json_model_summary.hpp"
#include "topomatch/model/descriptor.hpp"
#include "topomatch/match/model_similarity.hpp"
#include "topomatch/index/snapshot.hpp"
#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace topomatch::api {

/// summary_json plus metadata (parsed when it is JSON), the mesh report and
/// the points (with their spectral signatures when `spectral` is given).
nlohmann::json model_json(const storage::ModelRecord& record, const Descriptor& descriptor,
                          const SpectralDescriptor* spectral);
/// The query part of a search answer: mesh report, point counts, extraction times.
nlohmann::json query_summary_json(const Analysis& analysis);
/// The points of a descriptor (kind, vertex, position, g_norm, curvature,
/// and hks with a spectral descriptor of its points).
nlohmann::json points_json(const Descriptor& descriptor, const SpectralDescriptor* spectral = nullptr);
/// Matched pairs (json_match's {a, b, kind, similarity}) with the points'
/// positions; `query` may be null (then no query positions).
nlohmann::json pairs_json(const std::vector<PointMatch>& pairs, const Descriptor* query, const Descriptor& model);
/// The describe answer: mesh report, descriptor (with the spectral one), the
/// ShapeDNA eigenvalues and the D2 histogram.
nlohmann::json analysis_json(const Analysis& analysis);

}  // namespace topomatch::api
