// The one error type of topomatch: a stable code plus a message a person can act on.
// Codes are shared by every layer so that docs/api.md has a single table; the
// HTTP status for each code is chosen in one place, in api/.
#pragma once

#include <expected>
#include <string>
#include <string_view>

namespace topomatch {

enum class ErrorCode {
  // Mesh input (core).
  empty_input,             ///< no bytes, or a file of size 0
  unknown_format,          ///< the bytes are none of OFF, OBJ, PLY, STL
  parse_error,             ///< the format was recognised but the content is malformed
  non_finite_coordinates,  ///< a vertex coordinate is NaN or infinite
  index_out_of_range,      ///< a face names a vertex that does not exist
  too_few_faces,           ///< fewer faces than a closed surface needs, after repair
  zero_area,               ///< every face is degenerate
  mesh_too_large,          ///< over the configured vertex or face limit
  input_too_large,         ///< over the configured byte limit
  unrepairable_mesh,       ///< the polygon soup could not be turned into a manifold mesh
  io_error,                ///< a file could not be opened, read or written
  // Descriptor extraction (core).
  descriptor_failed,       ///< the mesh reads but no descriptor can be computed from it
  budget_exceeded,         ///< the extraction used up the CPU-time budget it was given
  // Storage.
  not_found,               ///< no model (or route) with that id
  conflict,                ///< stored descriptors do not fit the request (an older build's, other options): reindex
  corrupt_record,          ///< a stored blob or row failed validation
  database_error,          ///< SQLite reported an error
  database_busy,           ///< another connection held the database lock too long; retry later
  disk_full,               ///< the disk holding the database has no room left for the write
  // Requests (api/server).
  bad_parameter,           ///< a query parameter or CLI option is malformed or out of range
  body_too_large,          ///< the request body is over the configured limit
  headers_too_large,       ///< the request line and headers are over the size or field-count limit
  method_not_allowed,      ///< the route exists but not for this HTTP method
  unauthorized,            ///< an admin endpoint without a bearer token
  forbidden,               ///< a wrong token, or admin disabled
  timeout,                 ///< the client was too slow
  busy,                    ///< the extraction queue is full; retry later
  internal_error,          ///< a bug: an invariant broke; the message says where
};

/// Stable snake_case name of `code` ("mesh_too_large"): the `code` field of JSON errors.
std::string_view to_string(ErrorCode code) noexcept;

struct Error {
  ErrorCode code = ErrorCode::internal_error;
  std::string message;
};

template <class T>
using Expected = std::expected<T, Error>;

/// Shorthand for `std::unexpected(Error{code, message})`.
inline std::unexpected<Error> make_error(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

}  // namespace topomatch
