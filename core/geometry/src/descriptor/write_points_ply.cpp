// `describe --export`: the mesh's vertices coloured by the
// topological points of section 3.1, for a look at where the points fell.
#include "topomatch/descriptor/write_points_ply.hpp"

#include "topomatch/base/write_file.hpp"
#include "topomatch/mesh/read_mesh.hpp"

#include <array>
#include <exception>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace topomatch {

Expected<void> write_points_ply(const std::filesystem::path& mesh_path, const ReadOptions& read,
                                const Descriptor& descriptor, const std::filesystem::path& out_path) {
  auto loaded = read_mesh_file(mesh_path, read);
  if (!loaded) return std::unexpected(loaded.error());
  try {
    Mesh& mesh = loaded->mesh;
    // describe() numbers the vertices of the garbage-free mesh.
    if (mesh.has_garbage()) mesh.collect_garbage();
    using Rgb = std::array<unsigned, 3>;
    std::vector<Rgb> colour(mesh.number_of_vertices(), Rgb{170, 170, 170});
    for (const auto& p : descriptor.points) {
      if (p.vertex >= colour.size()) {
        return make_error(ErrorCode::internal_error, "point at vertex " + std::to_string(p.vertex) + " is outside " +
                                                         mesh_path.string() + " (" + std::to_string(colour.size()) +
                                                         " vertices): not the mesh it was computed from");
      }
      colour[p.vertex] = p.kind == PointKind::maximum ? Rgb{230, 30, 30} : Rgb{30, 60, 230};
    }
    std::ostringstream out;
    out << "ply\nformat ascii 1.0\ncomment topomatch describe: red = local maximum points, blue = saddles\n"
        << "element vertex " << mesh.number_of_vertices() << "\nproperty double x\nproperty double y\nproperty double z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
        << std::setprecision(9);
    for (auto v : mesh.vertices()) {
      const auto& p = mesh.point(v);
      const auto& c = colour[v.idx()];
      out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
    }
    return write_file(out_path, out.str());
  } catch (const std::exception& e) {
    return make_error(ErrorCode::internal_error, std::string("exporting points failed: ") + e.what());
  }
}

}  // namespace topomatch
