// OFF: "[ST][C][N][4][n]OFF", then "V F E", V vertex lines, F face lines.
#include "soup_parsers.hpp"
#include "soup_text.hpp"

namespace topomatch::detail {

bool is_off_keyword(std::string_view token) {
  if (!token.ends_with("OFF")) return false;
  token.remove_suffix(3);
  if (token.starts_with("ST")) token.remove_prefix(2);
  for (const char c : token)
    if (c != 'C' && c != 'N' && c != '4' && c != 'n') return false;
  return true;
}

Expected<PolygonSoup> off_soup(std::string_view text, const ReadOptions& options) {
  PolygonSoup soup;
  soup.format = MeshFormat::off;
  Lines lines(text, 0, '#');
  std::string_view line;
  if (!lines.next(line)) return make_error(ErrorCode::parse_error, "line 1: expected the OFF header");
  Tokens header(line);
  const std::string_view keyword = header.next();
  if (!is_off_keyword(keyword))
    return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "expected 'OFF', found " + quoted(keyword));
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos)
    return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + quoted(keyword) +
                                                  ": only 3D OFF is supported");
  // The counts may follow the keyword on the same line.
  std::string_view counts_line = header.rest();
  if (counts_line.empty()) {
    if (!lines.next(counts_line))
      return make_error(ErrorCode::parse_error, at_line(lines.line_number() + 1) + "expected the vertex and face counts");
  }
  Tokens counts(counts_line);
  std::int64_t vertex_count = -1;
  std::int64_t face_count = -1;
  if (!parsed_integer(counts.next(), vertex_count) || !parsed_integer(counts.next(), face_count) ||
      vertex_count < 0 || face_count < 0)
    return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "expected the vertex and face counts");
  if (auto ok = check_vertex_limit(static_cast<std::uint64_t>(vertex_count), options); !ok) return std::unexpected(ok.error());
  if (auto ok = check_face_limit(static_cast<std::uint64_t>(face_count), options); !ok) return std::unexpected(ok.error());
  // A vertex line needs at least 6 bytes ("0 0 0\n") and a face line 2 ("0\n");
  // the last line may lack its newline.
  const auto remaining = static_cast<std::uint64_t>(lines.remaining()) + 1;
  const auto vertices = static_cast<std::uint64_t>(vertex_count);
  const auto faces = static_cast<std::uint64_t>(face_count);
  if (vertices > remaining / 6 || faces > remaining / 2 || vertices * 6 + faces * 2 > remaining)
    return make_error(ErrorCode::parse_error,
                      at_line(lines.line_number()) + "the header declares " + std::to_string(vertex_count) +
                          " vertices and " + std::to_string(face_count) + " faces, more than the " +
                          std::to_string(remaining - 1) + " remaining bytes can hold");

  soup.points.reserve(static_cast<std::size_t>(vertex_count));
  for (std::int64_t i = 0; i < vertex_count; ++i) {
    if (auto ok = parse_budget(options, static_cast<std::uint64_t>(i) + 1); !ok) return std::unexpected(ok.error());
    if (!lines.next(line))
      return make_error(ErrorCode::parse_error, "unexpected end of file after " + std::to_string(i) + " of " +
                                                    std::to_string(vertex_count) + " vertices");
    Tokens tokens(line);
    auto p = point_from(tokens, at_line(lines.line_number()));
    if (!p) return std::unexpected(p.error());
    soup.points.push_back(*p);
  }
  soup.polygons.reserve(static_cast<std::size_t>(face_count));
  for (std::int64_t i = 0; i < face_count; ++i) {
    if (auto ok = parse_budget(options, static_cast<std::uint64_t>(i) + 1); !ok) return std::unexpected(ok.error());
    if (!lines.next(line))
      return make_error(ErrorCode::parse_error, "unexpected end of file after " + std::to_string(i) + " of " +
                                                    std::to_string(face_count) + " faces");
    Tokens tokens(line);
    std::int64_t size = 0;
    const std::string_view size_token = tokens.next();
    if (!parsed_integer(size_token, size) || size < 0)
      return make_error(ErrorCode::parse_error,
                        at_line(lines.line_number()) + "expected a face's vertex count, found " + quoted(size_token));
    if (static_cast<std::uint64_t>(size) > line.size())
      return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "face declares " +
                                                    std::to_string(size) + " vertices but the line is shorter");
    std::vector<std::size_t> polygon;
    polygon.reserve(static_cast<std::size_t>(size));
    for (std::int64_t k = 0; k < size; ++k) {
      const std::string_view token = tokens.next();
      std::int64_t index = 0;
      if (token.empty())
        return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "face declares " +
                                                      std::to_string(size) + " vertices but lists " +
                                                      std::to_string(k));
      if (!parsed_integer(token, index))
        return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "expected a vertex index, found " + quoted(token));
      if (index < 0 || index >= vertex_count)
        return make_error(ErrorCode::index_out_of_range, at_line(lines.line_number()) + "vertex index " +
                                                             std::to_string(index) + " is outside 0.." +
                                                             std::to_string(vertex_count - 1));
      polygon.push_back(static_cast<std::size_t>(index));
    }
    add_polygon(soup, std::move(polygon));
  }
  return soup;
}

}  // namespace topomatch::detail
