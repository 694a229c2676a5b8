#include "topomatch/api/media_type.hpp"

#include <algorithm>

namespace topomatch::api {

namespace {
constexpr std::size_t max_params = 16;

std::string_view trimmed(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string lowered(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; });
  return out;
}
}  // namespace

std::optional<std::string_view> MediaType::param(std::string_view key) const noexcept {
  for (const auto& [k, v] : params) {
    if (k == key) return std::string_view(v);
  }
  return std::nullopt;
}

std::optional<MediaType> parsed_media_type(std::string_view value) {
  MediaType result;
  auto semicolon = value.find(';');
  result.type = lowered(trimmed(value.substr(0, semicolon)));
  if (result.type.empty()) return std::nullopt;
  std::size_t i = semicolon == std::string_view::npos ? value.size() : semicolon + 1;
  while (i < value.size()) {
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t' || value[i] == ';')) ++i;
    if (i >= value.size()) break;
    auto eq = value.find('=', i);
    if (eq == std::string_view::npos) return std::nullopt;
    std::string key = lowered(trimmed(value.substr(i, eq - i)));
    if (key.empty() || key.find(';') != std::string::npos) return std::nullopt;
    i = eq + 1;
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
    std::string parsed;
    if (i < value.size() && value[i] == '"') {
      ++i;
      bool closed = false;
      while (i < value.size()) {
        char c = value[i++];
        if (c == '\\' && i < value.size()) {
          parsed.push_back(value[i++]);
        } else if (c == '"') {
          closed = true;
          break;
        } else {
          parsed.push_back(c);
        }
      }
      if (!closed) return std::nullopt;
      while (i < value.size() && value[i] != ';') {
        if (value[i] != ' ' && value[i] != '\t') return std::nullopt;
        ++i;
      }
    } else {
      auto end = value.find(';', i);
      if (end == std::string_view::npos) end = value.size();
      parsed = std::string(trimmed(value.substr(i, end - i)));
      i = end;
    }
    if (result.params.size() >= max_params) return std::nullopt;
    result.params.emplace_back(std::move(key), std::move(parsed));
  }
  return result;
}

std::optional<MeshFormat> mesh_format_from_content_type(std::string_view content_type) {
  auto media = parsed_media_type(content_type);
  if (!media) return std::nullopt;
  const std::string& t = media->type;
  auto slash = t.find('/');
  if (slash == std::string::npos) return std::nullopt;
  std::string_view subtype = std::string_view(t).substr(slash + 1);
  if (subtype.starts_with("x-")) subtype.remove_prefix(2);
  if (subtype.starts_with("vnd.")) subtype.remove_prefix(4);
  if (auto format = mesh_format_from_name(subtype)) return format;
  // Vendor trees such as application/vnd.ms-pki.stl end in the format's name.
  if (auto dot = subtype.rfind('.'); dot != std::string_view::npos) return mesh_format_from_name(subtype.substr(dot + 1));
  return std::nullopt;
}

}  // namespace topomatch::api
