// multipart/form-data (RFC 7578 over RFC 2046 section 5.1.1). Every index is
// checked against the body size before use; the parser is linear in the body.
#include "topomatch/api/multipart.hpp"

#include "topomatch/api/http_message.hpp"
#include "topomatch/api/media_type.hpp"

namespace topomatch::api {

namespace {
constexpr std::size_t max_boundary_bytes = 70;  // RFC 2046

std::unexpected<Error> malformed(std::string why) {
  return make_error(ErrorCode::bad_parameter, "multipart body: " + std::move(why));
}

bool valid_boundary(std::string_view b) noexcept {
  if (b.empty() || b.size() > max_boundary_bytes || b.back() == ' ') return false;
  for (char c : b) {
    if (c < ' ' || c > '~') return false;
  }
  return true;
}
}  // namespace

std::optional<std::string> multipart_boundary(std::string_view content_type) {
  auto media = parsed_media_type(content_type);
  if (!media || media->type != "multipart/form-data") return std::nullopt;
  auto boundary = media->param("boundary");
  if (!boundary || !valid_boundary(*boundary)) return std::nullopt;
  return std::string(*boundary);
}

Expected<std::vector<MultipartPart>> multipart_parts(std::string_view body, std::string_view boundary,
                                                     const MultipartLimits& limits) {
  if (!valid_boundary(boundary)) return malformed("invalid boundary");
  const std::string dash_boundary = "--" + std::string(boundary);
  const std::string delimiter = "\r\n" + dash_boundary;

  // The first delimiter may follow a preamble, which is ignored.
  std::size_t pos = 0;
  if (body.starts_with(dash_boundary)) {
    pos = dash_boundary.size();
  } else {
    auto found = body.find(delimiter);
    if (found == std::string_view::npos) return malformed("no opening boundary");
    pos = found + delimiter.size();
  }

  std::vector<MultipartPart> parts;
  for (;;) {
    // After a delimiter: "--" closes the body; otherwise optional blanks and CRLF.
    if (body.substr(pos).starts_with("--")) return parts;
    while (pos < body.size() && (body[pos] == ' ' || body[pos] == '\t')) ++pos;
    if (!body.substr(pos).starts_with("\r\n")) return malformed("boundary line not followed by CRLF");
    pos += 2;
    if (parts.size() >= limits.max_parts) {
      return malformed("more than " + std::to_string(limits.max_parts) + " parts");
    }

    MultipartPart part;
    bool have_disposition = false;
    std::size_t header_count = 0;
    for (;;) {
      auto eol = body.find("\r\n", pos);
      if (eol == std::string_view::npos) return malformed("part headers not terminated");
      std::string_view line = body.substr(pos, eol - pos);
      pos = eol + 2;
      if (line.empty()) break;
      if (line.size() > limits.max_header_line_bytes) return malformed("part header line too long");
      if (++header_count > limits.max_part_headers) return malformed("too many part headers");
      auto colon = line.find(':');
      if (colon == std::string_view::npos || colon == 0) return malformed("part header without ':'");
      std::string_view name = line.substr(0, colon);
      std::string_view value = line.substr(colon + 1);
      if (iequals(name, "Content-Disposition")) {
        auto disposition = parsed_media_type(value);
        if (!disposition || disposition->type != "form-data") {
          return malformed("Content-Disposition is not form-data");
        }
        auto field = disposition->param("name");
        if (!field) return malformed("Content-Disposition without a name");
        part.name = std::string(*field);
        if (auto filename = disposition->param("filename")) part.filename = std::string(*filename);
        have_disposition = true;
      } else if (iequals(name, "Content-Type")) {
        auto start = value.find_first_not_of(" \t");
        part.content_type = start == std::string_view::npos ? std::string{} : std::string(value.substr(start));
      }
    }
    if (!have_disposition) return malformed("part without Content-Disposition");

    auto end = body.find(delimiter, pos);
    if (end == std::string_view::npos) return malformed("no closing boundary");
    part.body = body.substr(pos, end - pos);
    parts.push_back(std::move(part));
    pos = end + delimiter.size();
  }
}

}  // namespace topomatch::api
