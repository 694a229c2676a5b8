// The JSON view of one search hit, shared by the API's search answers and
// `topomatch search --db --json` so that both name the fields alike.
#pragma once

#include "topomatch/index/snapshot.hpp"
#include "topomatch/model/method.hpp"

#include <nlohmann/json.hpp>

namespace topomatch::api {

/// scores_json of the method (json_match.hpp) and the stored model's id, name
/// and label (null when unknown); the spectral method adds "via": [{id, name}],
/// the models the collection reached it through.
nlohmann::json hit_json(const index::SnapshotHit& hit, Method method);

}  // namespace topomatch::api
