// The mesh file formats topomatch reads and writes, and their names. Header
// only, so that every layer can name a format without linking the geometry.
#pragma once

#include <optional>
#include <string_view>

namespace topomatch {

enum class MeshFormat { off, obj, ply, stl };

/// "off", "obj", "ply", "stl".
constexpr std::string_view to_string(MeshFormat format) noexcept {
  switch (format) {
    case MeshFormat::off: return "off";
    case MeshFormat::obj: return "obj";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
  }
  return "off";
}

/// Parses a format name or file extension, case-insensitive, with or without a
/// leading dot ("OFF", ".stl"); nullopt when it is none of the four.
constexpr std::optional<MeshFormat> mesh_format_from_name(std::string_view name) noexcept {
  if (!name.empty() && name.front() == '.') name.remove_prefix(1);
  if (name.size() != 3) return std::nullopt;
  for (const MeshFormat format : {MeshFormat::off, MeshFormat::obj, MeshFormat::ply, MeshFormat::stl}) {
    const std::string_view key = to_string(format);
    bool same = true;
    for (std::size_t i = 0; i < 3; ++i) {
      const char c = name[i] >= 'A' && name[i] <= 'Z' ? static_cast<char>(name[i] - 'A' + 'a') : name[i];
      same = same && c == key[i];
    }
    if (same) return format;
  }
  return std::nullopt;
}

}  // namespace topomatch
