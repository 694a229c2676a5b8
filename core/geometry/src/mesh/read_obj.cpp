// OBJ: "v x y z", "f a b c" with a, a/t, a//n, a/t/n and negative (relative)
// indices; every other statement (vt, vn, g, o, s, usemtl, l, ...) is ignored.
#include "soup_parsers.hpp"
#include "soup_text.hpp"

namespace topomatch::detail {

Expected<PolygonSoup> obj_soup(std::string_view text, const ReadOptions& options) {
  PolygonSoup soup;
  soup.format = MeshFormat::obj;
  Lines lines(text, 0, '#');
  std::string_view line;
  while (lines.next(line)) {
    if (auto ok = parse_budget(options, lines.line_number()); !ok) return std::unexpected(ok.error());
    Tokens tokens(line);
    const std::string_view keyword = tokens.next();
    if (keyword == "v") {
      if (auto ok = check_vertex_limit(soup.points.size() + 1, options); !ok) return std::unexpected(ok.error());
      auto p = point_from(tokens, at_line(lines.line_number()));
      if (!p) return std::unexpected(p.error());
      soup.points.push_back(*p);
    } else if (keyword == "f") {
      if (auto ok = check_face_limit(soup.polygons.size() + 1, options); !ok) return std::unexpected(ok.error());
      std::vector<std::size_t> polygon;
      for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
        const std::string_view position = token.substr(0, token.find('/'));
        std::int64_t index = 0;
        if (!parsed_integer(position, index))
          return make_error(ErrorCode::parse_error, at_line(lines.line_number()) + "expected a vertex index, found " + quoted(token));
        const auto count = static_cast<std::int64_t>(soup.points.size());
        const std::int64_t resolved = index < 0 ? count + index : index - 1;
        if (index == 0 || resolved < 0 || resolved >= count)
          return make_error(ErrorCode::index_out_of_range,
                            at_line(lines.line_number()) + "vertex index " + std::to_string(index) + " does not name one of the " +
                                std::to_string(count) + " vertices defined so far");
        polygon.push_back(static_cast<std::size_t>(resolved));
      }
      add_polygon(soup, std::move(polygon));
    }
  }
  if (soup.points.empty() && soup.polygons.empty())
    return make_error(ErrorCode::parse_error, "no 'v' or 'f' statements: not a mesh");
  return soup;
}

}  // namespace topomatch::detail
