// STL: triangles with their own copies of the corners; identical positions
// (exact match) are merged into one vertex to rebuild connectivity.
#include "soup_parsers.hpp"
#include "soup_text.hpp"

#include <bit>
#include <unordered_map>

namespace topomatch::detail {

namespace {

struct PointHash {
  std::size_t operator()(const std::array<double, 3>& p) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (const double x : p) {
      h ^= std::bit_cast<std::uint64_t>(x);
      h *= 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

class PointMerger {
public:
  explicit PointMerger(PolygonSoup& soup) : soup_(soup) {}
  std::size_t index(std::array<double, 3> p) {
    for (double& x : p)
      if (x == 0.0) x = 0.0;  // -0.0 and 0.0 are the same position
    const auto [it, inserted] = index_.try_emplace(p, soup_.points.size());
    if (inserted) soup_.points.push_back(p);
    return it->second;
  }
  void reserve(std::size_t n) { index_.reserve(n); }

private:
  PolygonSoup& soup_;
  std::unordered_map<std::array<double, 3>, std::size_t, PointHash> index_;
};

}  // namespace

std::uint32_t stl_declared_triangles(std::string_view bytes) {
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) count = std::byteswap(count);
  return count;
}

bool is_exact_binary_stl(std::string_view bytes) {
  return bytes.size() >= stl_header_bytes &&
         (bytes.size() - stl_header_bytes) == std::uint64_t{stl_declared_triangles(bytes)} * stl_triangle_bytes;
}

Expected<PolygonSoup> binary_stl_soup(std::string_view bytes, const ReadOptions& options) {
  PolygonSoup soup;
  soup.format = MeshFormat::stl;
  soup.binary = true;
  if (bytes.size() < stl_header_bytes)
    return make_error(ErrorCode::parse_error, "binary STL needs at least 84 bytes, the file has " + std::to_string(bytes.size()));
  const std::uint64_t count = stl_declared_triangles(bytes);
  const std::uint64_t needed = stl_header_bytes + count * stl_triangle_bytes;
  if (needed > bytes.size())
    return make_error(ErrorCode::parse_error, "byte 80: binary STL declares " + std::to_string(count) + " triangles (" +
                                                  std::to_string(needed) + " bytes) but the file has " +
                                                  std::to_string(bytes.size()) + " bytes");
  if (needed < bytes.size())
    soup.warnings.push_back(std::to_string(bytes.size() - needed) + " bytes after the last STL triangle ignored");
  if (auto ok = check_face_limit(count, options); !ok) return std::unexpected(ok.error());
  PointMerger merger(soup);
  merger.reserve(static_cast<std::size_t>(count / 2 + 1));
  soup.polygons.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t t = 0; t < count; ++t) {
    if (auto ok = parse_budget(options, t + 1); !ok) return std::unexpected(ok.error());
    const std::size_t base = stl_header_bytes + static_cast<std::size_t>(t) * stl_triangle_bytes + 12;
    std::vector<std::size_t> triangle;
    triangle.reserve(3);
    for (std::size_t corner = 0; corner < 3; ++corner) {
      std::array<double, 3> p{};
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::size_t at = base + corner * 12 + axis * 4;
        std::uint32_t bits = 0;
        std::memcpy(&bits, bytes.data() + at, 4);
        if constexpr (std::endian::native == std::endian::big) bits = std::byteswap(bits);
        const float x = std::bit_cast<float>(bits);
        if (!std::isfinite(x))
          return make_error(ErrorCode::non_finite_coordinates, at_byte(at) + "coordinate is not a finite number");
        p[axis] = x;
      }
      triangle.push_back(merger.index(p));
    }
    if (auto ok = check_vertex_limit(soup.points.size(), options); !ok) return std::unexpected(ok.error());
    add_polygon(soup, std::move(triangle));
  }
  return soup;
}

namespace {

/// ASCII STL, read as a stream of tokens over lines (the keywords' layout on
/// lines varies between writers).
class TokenStream {
public:
  explicit TokenStream(std::string_view text) : lines_(text, 0, '\0'), tokens_("") {}
  std::string_view next() {
    std::string_view token = tokens_.next();
    while (token.empty()) {
      std::string_view line;
      if (!lines_.next(line)) return {};
      tokens_ = Tokens(line);
      token = tokens_.next();
    }
    return token;
  }
  void skip_line() { tokens_ = Tokens(""); }
  std::size_t line() const { return lines_.line_number(); }

private:
  Lines lines_;
  Tokens tokens_;
};

}  // namespace

Expected<PolygonSoup> ascii_stl_soup(std::string_view text, const ReadOptions& options) {
  PolygonSoup soup;
  soup.format = MeshFormat::stl;
  TokenStream tokens(text.substr(text_start(text)));
  PointMerger merger(soup);
  auto expect = [&](std::string_view keyword) -> Expected<void> {
    const std::string_view token = tokens.next();
    if (token != keyword)
      return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected '" + std::string(keyword) +
                                                    "', found " + (token.empty() ? std::string("end of file") : quoted(token)));
    return {};
  };
  if (auto ok = expect("solid"); !ok) return std::unexpected(ok.error());
  tokens.skip_line();  // the solid's name
  bool ended = false;
  for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
    if (token == "endsolid") {
      ended = true;
      tokens.skip_line();
      continue;
    }
    if (token == "solid") {  // several solids in one file
      tokens.skip_line();
      continue;
    }
    if (auto ok = parse_budget(options, soup.polygons.size() + 1); !ok) return std::unexpected(ok.error());
    if (token != "facet")
      return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected 'facet', found " + quoted(token));
    if (auto ok = expect("normal"); !ok) return std::unexpected(ok.error());
    for (int i = 0; i < 3; ++i) {
      double ignored = 0.0;
      const std::string_view n = tokens.next();
      if (parsed_double(n, ignored) == Number::bad)
        return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected a normal component, found " + quoted(n));
    }
    if (auto ok = expect("outer"); !ok) return std::unexpected(ok.error());
    if (auto ok = expect("loop"); !ok) return std::unexpected(ok.error());
    if (auto ok = check_face_limit(soup.polygons.size() + 1, options); !ok) return std::unexpected(ok.error());
    std::vector<std::size_t> polygon;
    for (token = tokens.next(); token == "vertex"; token = tokens.next()) {
      std::array<double, 3> p{};
      for (double& x : p) {
        const std::string_view c = tokens.next();
        switch (const Number n = parsed_double(c, x)) {
          case Number::ok: break;
          case Number::bad:
            return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected 3 coordinates, found " + quoted(c));
          case Number::non_finite:
          case Number::out_of_range:
            return make_error(ErrorCode::non_finite_coordinates,
                              at_line(tokens.line()) + "coordinate " + quoted(c) + number_problem(n));
        }
      }
      polygon.push_back(merger.index(p));
      if (auto ok = check_vertex_limit(soup.points.size(), options); !ok) return std::unexpected(ok.error());
    }
    if (token != "endloop")
      return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected 'vertex' or 'endloop', found " +
                                                    (token.empty() ? std::string("end of file") : quoted(token)));
    if (auto ok = expect("endfacet"); !ok) return std::unexpected(ok.error());
    add_polygon(soup, std::move(polygon));
  }
  if (!ended) soup.warnings.push_back("ASCII STL without 'endsolid'");
  return soup;
}

}  // namespace topomatch::detail
