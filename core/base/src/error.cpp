#include "topomatch/base/error.hpp"

namespace topomatch {

std::string_view to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::empty_input: return "empty_input";
    case ErrorCode::unknown_format: return "unknown_format";
    case ErrorCode::parse_error: return "parse_error";
    case ErrorCode::non_finite_coordinates: return "non_finite_coordinates";
    case ErrorCode::index_out_of_range: return "index_out_of_range";
    case ErrorCode::too_few_faces: return "too_few_faces";
    case ErrorCode::zero_area: return "zero_area";
    case ErrorCode::mesh_too_large: return "mesh_too_large";
    case ErrorCode::input_too_large: return "input_too_large";
    case ErrorCode::unrepairable_mesh: return "unrepairable_mesh";
    case ErrorCode::io_error: return "io_error";
    case ErrorCode::descriptor_failed: return "descriptor_failed";
    case ErrorCode::budget_exceeded: return "budget_exceeded";
    case ErrorCode::not_found: return "not_found";
    case ErrorCode::conflict: return "conflict";
    case ErrorCode::corrupt_record: return "corrupt_record";
    case ErrorCode::database_error: return "database_error";
    case ErrorCode::database_busy: return "database_busy";
    case ErrorCode::disk_full: return "disk_full";
    case ErrorCode::bad_parameter: return "bad_parameter";
    case ErrorCode::body_too_large: return "body_too_large";
    case ErrorCode::headers_too_large: return "headers_too_large";
    case ErrorCode::method_not_allowed: return "method_not_allowed";
    case ErrorCode::unauthorized: return "unauthorized";
    case ErrorCode::forbidden: return "forbidden";
    case ErrorCode::timeout: return "timeout";
    case ErrorCode::busy: return "busy";
    case ErrorCode::internal_error: return "internal_error";
  }
  return "internal_error";
}

}  // namespace topomatch
