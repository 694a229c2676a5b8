// The one place where error codes become HTTP statuses and JSON bodies.
#pragma once

#include "topomatch/error.hpp"

#include <nlohmann/json.hpp>

namespace topomatch::api {

/// The HTTP status for `code` (docs/api.md has the table).
unsigned http_status(ErrorCode code) noexcept;

/// {"error": {"code": "...", "message": "..."}}
nlohmann::json error_json(const Error& error);

}  // namespace topomatch::api
