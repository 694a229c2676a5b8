#include "topomatch/shapes/write_generated_shape.hpp"

#include "topomatch/mesh/write_mesh.hpp"
#include "topomatch/shapes/generate_shape.hpp"

namespace topomatch {

Expected<ShapeTruth> write_generated_shape(const ShapeOptions& options, const std::filesystem::path& path) {
  auto shape = generate_shape(options);
  if (!shape) return std::unexpected(shape.error());
  if (auto written = write_mesh_file(shape->mesh, path); !written) return std::unexpected(written.error());
  return std::move(shape->truth);
}

}  // namespace topomatch
