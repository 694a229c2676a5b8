// Internal: the polygon soup that the format parsers produce and the CGAL
// repair step (read_mesh.cpp) consumes. Kept free of CGAL so that the parsers
// build fast and the fuzzer exercises them directly.
#pragma once

#include "topomatch/base/error.hpp"
#include "topomatch/model/mesh_report.hpp"
#include "topomatch/mesh/read_options.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace topomatch::detail {

/// Points and polygons exactly as the file lists them (0-based indices, all
/// checked to be < points.size(), every polygon with at least 3 entries).
struct PolygonSoup {
  MeshFormat format = MeshFormat::off;
  bool binary = false;
  std::vector<std::array<double, 3>> points;  ///< all finite
  std::vector<std::vector<std::size_t>> polygons;
  std::uint64_t short_polygons_dropped = 0;  ///< faces with fewer than 3 vertices
  std::vector<std::string> warnings;
};

/// The format and encoding the bytes look like, from content alone; nullopt
/// when they look like none of OFF, OBJ, PLY, STL.
struct SniffedFormat {
  MeshFormat format;
  bool binary;
};
std::optional<SniffedFormat> sniffed_format(std::string_view bytes) noexcept;

/// Parses `bytes` (already checked non-empty and within options.max_bytes).
/// The content decides the format; `hint` is used only when the content is
/// ambiguous. Bounded: no allocation larger than the bytes can justify, no
/// recursion, no exceptions except std::bad_alloc.
/// Errors: unknown_format, parse_error, non_finite_coordinates,
/// index_out_of_range, mesh_too_large.
Expected<PolygonSoup> polygon_soup(std::string_view bytes, std::optional<MeshFormat> hint,
                                   const ReadOptions& options);

}  // namespace topomatch::detail
