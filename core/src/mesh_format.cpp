// Names of the mesh formats: used by the reader (extension hints), the writer
// and every report. Kept apart from the parsers so that it builds without CGAL.
#include "topomatch/mesh_report.hpp"

#include <cctype>

namespace topomatch {

std::string_view to_string(MeshFormat format) noexcept {
  switch (format) {
    case MeshFormat::off: return "off";
    case MeshFormat::obj: return "obj";
    case MeshFormat::ply: return "ply";
    case MeshFormat::stl: return "stl";
  }
  return "off";
}

std::optional<MeshFormat> mesh_format_from_name(std::string_view name) noexcept {
  if (!name.empty() && name.front() == '.') name.remove_prefix(1);
  if (name.size() != 3) return std::nullopt;
  char lower[3];
  for (std::size_t i = 0; i < 3; ++i)
    lower[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
  const std::string_view key(lower, 3);
  if (key == "off") return MeshFormat::off;
  if (key == "obj") return MeshFormat::obj;
  if (key == "ply") return MeshFormat::ply;
  if (key == "stl") return MeshFormat::stl;
  return std::nullopt;
}

}  // namespace topomatch
