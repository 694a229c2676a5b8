#include "check.hpp"

#include "app/refuse.hpp"
#include "topomatch/api/json_mesh_report.hpp"
#include "topomatch/descriptor/analyze.hpp"
#include "topomatch/mesh/check_mesh.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>
#include <string>

namespace topomatch::cli {
namespace {

std::string repairs_text(const MeshReport& r) {
  std::ostringstream out;
  const auto item = [&](std::uint64_t n, const char* what) {
    if (n > 0) out << (out.tellp() > 0 ? ", " : "") << n << ' ' << what;
  };
  item(r.duplicate_vertices_merged, "duplicate vertices merged");
  item(r.isolated_vertices_removed, "isolated vertices removed");
  item(r.degenerate_faces_removed, "degenerate faces removed");
  item(r.duplicate_faces_removed, "duplicate faces removed");
  item(r.polygons_triangulated, "polygons triangulated");
  item(r.non_manifold_vertices_split, "non-manifold vertices split");
  if (r.components_dropped > 0)
    out << (out.tellp() > 0 ? ", " : "") << r.components_dropped << " smaller components dropped (area "
        << r.dropped_area << ")";
  if (r.reoriented) out << (out.tellp() > 0 ? ", " : "") << "faces reoriented";
  return out.tellp() > 0 ? out.str() : "none";
}

/// What the descriptors are computed on: the mesh as read, the wrap of its
/// parts, and whether analyze() refines it first (default_refine_below).
std::string surface_text(const MeshReport& r) {
  std::ostringstream out;
  if (r.wrapped_parts > 0)
    out << "wrapped: " << r.wrapped_parts << (r.wrapped_parts == 1 ? " part" : " parts")
        << " joined in one closed surface (alpha " << r.wrap_alpha << ", offset " << r.wrap_offset << ")";
  else
    out << "as read";
  if (r.vertices < default_refine_below)
    out << "; refined (midpoint subdivision) from " << r.vertices << " to at least " << default_refine_vertices / 2
        << " vertices before describing";
  return out.str();
}

void print_report(const std::filesystem::path& path, const MeshReport& r) {
  std::cout << path.string() << ": usable\n"
            << "  format    " << to_string(r.format) << (r.binary ? " (binary)" : " (ascii)") << ", "
            << r.input_bytes << " bytes\n"
            << "  as read   " << r.input_vertices << " vertices, " << r.input_faces << " faces\n"
            << "  mesh      " << r.vertices << " vertices, " << r.faces << " triangles, " << r.edges << " edges\n"
            << "  topology  genus " << r.genus << ", " << r.boundary_loops << " boundary loops\n"
            << "  bbox      [" << r.bbox_min[0] << ", " << r.bbox_min[1] << ", " << r.bbox_min[2] << "] to ["
            << r.bbox_max[0] << ", " << r.bbox_max[1] << ", " << r.bbox_max[2] << "]\n"
            << "  area      " << r.area << "\n"
            << "  repairs   " << repairs_text(r) << "\n"
            << "  surface   " << surface_text(r) << "\n";
  for (const std::string& w : r.warnings) std::cout << "  warning   " << w << "\n";
}

}  // namespace

int run_check(const CheckArgs& args) {
  auto result = check_mesh_file(args.mesh, args.read);
  if (!result) {
    if (args.json)
      std::cout << nlohmann::json{{"error",
                                   {{"code", std::string(to_string(result.error().code))},
                                    {"message", result.error().message}}}}
                       .dump(2)
                << "\n";
    return refuse(args.mesh, result.error());
  }
  if (args.json)
    std::cout << nlohmann::json(*result).dump(2) << "\n";
  else
    print_report(args.mesh, *result);
  return 0;
}

}  // namespace topomatch::cli
