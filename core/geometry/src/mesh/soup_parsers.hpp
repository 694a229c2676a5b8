// Internal: one parser per mesh format (read_off.cpp, read_obj.cpp,
// read_ply.cpp, read_stl.cpp), and what the sniffing in polygon_soup.cpp needs
// of them. Each returns the soup or an error naming the line or byte.
#pragma once

#include "polygon_soup.hpp"

#include "topomatch/base/cpu_budget.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace topomatch::detail {

/// The CPU budget, checked once every 65,536 items a parser reads (about 10
/// ms of parsing): a 7 MB text takes longer to parse than a small budget.
inline Expected<void> parse_budget(const ReadOptions& options, std::uint64_t item) {
  if ((item & 0xFFFF) != 0) return {};
  return check_budget(options.budget, "parsing");
}

/// "[ST][C][N][4][n]OFF": the first token of an OFF file.
bool is_off_keyword(std::string_view token);
Expected<PolygonSoup> off_soup(std::string_view text, const ReadOptions& options);

Expected<PolygonSoup> obj_soup(std::string_view text, const ReadOptions& options);

Expected<PolygonSoup> ply_soup(std::string_view bytes, const ReadOptions& options);

inline constexpr std::size_t stl_header_bytes = 84;
inline constexpr std::size_t stl_triangle_bytes = 50;
/// The triangle count a binary STL's header declares (at least
/// stl_header_bytes bytes).
std::uint32_t stl_declared_triangles(std::string_view bytes);
/// Whether the bytes are a binary STL of exactly the declared size.
bool is_exact_binary_stl(std::string_view bytes);
Expected<PolygonSoup> binary_stl_soup(std::string_view bytes, const ReadOptions& options);
Expected<PolygonSoup> ascii_stl_soup(std::string_view text, const ReadOptions& options);

}  // namespace topomatch::detail
