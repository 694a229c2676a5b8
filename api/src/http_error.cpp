#include "topomatch/api/http_error.hpp"

namespace topomatch::api {

unsigned http_status(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::empty_input:
    case ErrorCode::parse_error:
    case ErrorCode::non_finite_coordinates:
    case ErrorCode::index_out_of_range:
    case ErrorCode::too_few_faces:
    case ErrorCode::zero_area:
    case ErrorCode::unrepairable_mesh:
    case ErrorCode::descriptor_failed:
    case ErrorCode::budget_exceeded: return 422;
    case ErrorCode::mesh_too_large:
    case ErrorCode::input_too_large:
    case ErrorCode::body_too_large: return 413;
    case ErrorCode::unknown_format: return 415;
    case ErrorCode::headers_too_large: return 431;  // RFC 6585
    case ErrorCode::bad_parameter: return 400;
    case ErrorCode::unauthorized: return 401;
    case ErrorCode::forbidden: return 403;
    case ErrorCode::not_found: return 404;
    case ErrorCode::method_not_allowed: return 405;
    case ErrorCode::conflict: return 409;
    case ErrorCode::timeout: return 408;
    case ErrorCode::busy:
    case ErrorCode::database_busy: return 503;
    case ErrorCode::disk_full: return 507;  // RFC 4918 Insufficient Storage
    case ErrorCode::io_error:
    case ErrorCode::corrupt_record:
    case ErrorCode::database_error:
    case ErrorCode::internal_error: return 500;
  }
  return 500;
}

nlohmann::json error_json(const Error& error) {
  return {{"error", {{"code", std::string(to_string(error.code))}, {"message", error.message}}}};
}

Response error_response(const Error& error) {
  Response response;
  response.status = http_status(error.code);
  // Messages may quote client bytes (a name, a reader's parse error): replace
  // invalid UTF-8 instead of letting dump() throw.
  response.body = error_json(error).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (error.code == ErrorCode::unauthorized) response.headers.push_back({"WWW-Authenticate", "Bearer"});
  if (error.code == ErrorCode::busy || error.code == ErrorCode::database_busy) {
    response.headers.push_back({"Retry-After", std::to_string(busy_retry_after_seconds)});
  }
  return response;
}

}  // namespace topomatch::api
