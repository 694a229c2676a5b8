// Header values of the form `type; key=value; key="quoted value"`
// (Content-Type, Content-Disposition), parsed without trusting them.
#pragma once

#include "topomatch/model/mesh_report.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace topomatch::api {

struct MediaType {
  std::string type;  ///< lower-cased, e.g. "multipart/form-data" or "form-data"
  std::vector<std::pair<std::string, std::string>> params;  ///< keys lower-cased, values unquoted

  /// The value of parameter `key` (lower case), or nullopt.
  std::optional<std::string_view> param(std::string_view key) const noexcept;
};

/// Parses `value`; nullopt when it is empty, has an unterminated quoted string,
/// more than 16 parameters, or a parameter without '='.
std::optional<MediaType> parsed_media_type(std::string_view value);

/// The mesh format a Content-Type names: model/stl, model/obj, model/x-off,
/// application/x-ply... (see docs/api.md); nullopt for generic types such as
/// application/octet-stream or text/plain, which mean "sniff the bytes".
std::optional<MeshFormat> mesh_format_from_content_type(std::string_view content_type);

}  // namespace topomatch::api
