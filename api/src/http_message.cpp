#include "topomatch/api/http_message.hpp"

#include <cstdint>

namespace topomatch::api {

namespace {
char ascii_lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::optional<std::string_view> find_header(const std::vector<Header>& headers, std::string_view name) noexcept {
  for (const auto& h : headers) {
    if (iequals(h.name, name)) return std::string_view(h.value);
  }
  return std::nullopt;
}
}  // namespace

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  }
  return true;
}

namespace {
std::string_view trimmed(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Calls `item` with each trimmed element of a comma-separated header value
/// until it returns true; whether one did.
template <class F>
bool any_item(std::string_view list, F item) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    if (item(trimmed(list.substr(0, comma)))) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

std::string_view opaque_tag(std::string_view tag) noexcept {
  if (tag.starts_with("W/")) tag.remove_prefix(2);
  return tag;
}
}  // namespace

bool etag_matches(std::string_view if_none_match, std::string_view etag) noexcept {
  return any_item(if_none_match, [&](std::string_view tag) {
    return tag == "*" || (!tag.empty() && opaque_tag(tag) == opaque_tag(etag));
  });
}

bool accepts_gzip(std::string_view accept_encoding) noexcept {
  return any_item(accept_encoding, [](std::string_view item) {
    const auto semicolon = item.find(';');
    const std::string_view coding = trimmed(item.substr(0, semicolon));
    if (!iequals(coding, "gzip") && coding != "*") return false;
    if (semicolon == std::string_view::npos) return true;
    std::string_view param = trimmed(item.substr(semicolon + 1));
    if (!(param.starts_with("q=") || param.starts_with("Q="))) return true;
    param.remove_prefix(2);
    // q=0, q=0.0, q=0.00, q=0.000 refuse; anything else accepts.
    return param.find_first_not_of("0.") != std::string_view::npos;
  });
}

std::optional<std::string_view> Request::header(std::string_view name) const noexcept {
  return find_header(headers, name);
}

std::optional<std::string_view> Response::header(std::string_view name) const noexcept {
  return find_header(headers, name);
}

std::string echoed(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  return std::string(text.substr(0, max)) + "... (" + std::to_string(text.size()) + " bytes)";
}

bool valid_utf8(std::string_view text) noexcept {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xe0) == 0xc0) {
      n = 1, cp = c & 0x1f, min = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      n = 2, cp = c & 0x0f, min = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      n = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= text.size()) return false;
      const auto b = static_cast<unsigned char>(text[i + k]);
      if ((b & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3f);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += n + 1;
  }
  return true;
}

}  // namespace topomatch::api
