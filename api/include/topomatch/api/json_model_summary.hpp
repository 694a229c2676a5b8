// The JSON view of one row of the model list, shared by GET /api/v1/models and
// `topomatch models --json` so that both name the fields alike.
#pragma once

#include "topomatch/storage/store.hpp"

#include <nlohmann/json.hpp>

namespace topomatch::api {

/// {id, name, label (null when unknown), format, sha256, vertices, faces,
/// created, has_mesh}. Names are stored bytes: dump with
/// error_handler_t::replace, since they need not be UTF-8.
nlohmann::json summary_json(const storage::ModelSummary& summary);

}  // namespace topomatch::api
