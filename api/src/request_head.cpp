#include "topomatch/api/request_head.hpp"

#include "topomatch/api/http_message.hpp"

#include <string>
#include <vector>

namespace topomatch::api {

namespace {
Error refused(std::string why) { return Error{ErrorCode::bad_parameter, "malformed HTTP request: " + std::move(why)}; }

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Header values quoted in messages are cut short and kept printable.
std::string quoted(std::string_view value) {
  std::string out;
  for (char c : value.substr(0, 64)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return "'" + out + (value.size() > 64 ? "...'" : "'");
}

/// The first CR or LF of `bytes` that is not part of a CRLF, refused. With
/// `lone_cr` false only a bare LF is looked for (a head still arriving may
/// end in the CR of a CRLF).
std::optional<Error> line_ending_error(std::string_view bytes, bool lone_cr) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (lone_cr && bytes[i] == '\r' && (i + 1 == bytes.size() || bytes[i + 1] != '\n'))
      return refused("a CR not followed by LF");
    if (bytes[i] == '\n' && (i == 0 || bytes[i - 1] != '\r')) return refused("a line ended by LF without CR");
  }
  return std::nullopt;
}
}  // namespace

std::optional<Error> bare_lf_error(std::string_view bytes) { return line_ending_error(bytes, false); }

std::optional<Error> framing_error(std::string_view head) {
  if (auto error = line_ending_error(head, true)) return error;
  std::vector<std::string_view> codings;
  bool has_transfer_encoding = false, has_content_length = false, first = true, http10 = false;
  int hosts = 0, authorizations = 0;
  while (!head.empty()) {
    const auto end = head.find("\r\n");
    const std::string_view line = head.substr(0, end);
    head = end == std::string_view::npos ? std::string_view{} : head.substr(end + 2);
    if (first) {
      first = false;
      http10 = line.ends_with(" HTTP/1.0");
      continue;
    }
    if (line.empty()) continue;
    if (line.front() == ' ' || line.front() == '\t') return refused("obsolete line folding (a header line starting with whitespace)");
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) continue;  // the HTTP parser refuses it with its own message
    const std::string_view name = line.substr(0, colon);
    if (!name.empty() && (name.back() == ' ' || name.back() == '\t'))
      return refused("whitespace between the header name " + quoted(trimmed(name)) + " and its colon");
    const std::string_view value = trimmed(line.substr(colon + 1));
    if (iequals(name, "Content-Length")) has_content_length = true;
    if (iequals(name, "Host")) ++hosts;
    if (iequals(name, "Authorization")) ++authorizations;
    if (!iequals(name, "Transfer-Encoding")) continue;
    has_transfer_encoding = true;
    std::string_view list = value;
    while (true) {
      const auto comma = list.find(',');
      const std::string_view coding = trimmed(list.substr(0, comma));
      if (!coding.empty()) codings.push_back(coding);
      if (comma == std::string_view::npos) break;
      list.remove_prefix(comma + 1);
    }
  }
  // RFC 9112 3.2: an HTTP/1.1 request has exactly one Host; a second
  // Authorization would let two readers authenticate different requests.
  if (hosts == 0 && !http10) return refused("an HTTP/1.1 request without Host");
  if (hosts > 1) return refused("two Host headers");
  if (authorizations > 1) return refused("two Authorization headers");
  if (!has_transfer_encoding) return std::nullopt;
  if (http10) return refused("Transfer-Encoding in an HTTP/1.0 request");
  if (has_content_length) return refused("Transfer-Encoding together with Content-Length");
  if (codings.empty()) return refused("an empty Transfer-Encoding");
  if (!iequals(codings.back(), "chunked"))
    return refused("Transfer-Encoding " + quoted(codings.back()) + " is not chunked: the body's end is unknown");
  if (codings.size() > 1)
    return refused("Transfer-Encoding with more than chunked: no transfer coding but chunked is decoded here");
  return std::nullopt;
}

}  // namespace topomatch::api
