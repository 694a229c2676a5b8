// Bounded parsers for OFF, OBJ, PLY and STL into a polygon soup. Every
// parser reads untrusted bytes: counts declared in a header are
// checked against the bytes that remain before anything is reserved, loops are
// bounded by the input size, and errors name the line (ASCII) or the byte
// offset (binary) where the content went wrong.
#include "polygon_soup.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <unordered_map>

namespace topomatch::detail {
namespace {

// ---------------------------------------------------------------------------
// Text helpers

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits one line into whitespace-separated tokens, without allocating.
class Tokens {
public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  /// The next token, or an empty view at the end of the line.
  std::string_view next() {
    while (!rest_.empty() && is_space(rest_.front())) rest_.remove_prefix(1);
    std::size_t n = 0;
    while (n < rest_.size() && !is_space(rest_[n])) ++n;
    const std::string_view token = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return token;
  }
  std::string_view rest() const { return trimmed(rest_); }

private:
  std::string_view rest_;
};

/// Iterates over the lines of a text, stripping comments and skipping blank lines.
class Lines {
public:
  Lines(std::string_view text, std::size_t start, char comment)
      : text_(text), pos_(start), comment_(comment) {}

  /// The next non-blank line (comment removed), false at the end of the text.
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view raw = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (comment_ != '\0') raw = raw.substr(0, raw.find(comment_));
      raw = trimmed(raw);
      if (!raw.empty()) {
        line = raw;
        return true;
      }
    }
    return false;
  }
  std::size_t line_number() const { return line_; }
  std::size_t offset() const { return std::min(pos_, text_.size()); }
  std::size_t remaining() const { return text_.size() - offset(); }

private:
  std::string_view text_;
  std::size_t pos_;
  char comment_;
  std::size_t line_ = 0;
};

enum class Number { ok, bad, non_finite };

Number parsed_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return Number::bad;
  const char* first = token.data();
  const char* last = first + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return Number::bad;
  if (ec == std::errc::result_out_of_range) {
    // from_chars does not say whether it overflowed or underflowed; strtod does.
    char buffer[64];
    if (token.size() >= sizeof buffer) return Number::non_finite;
    std::memcpy(buffer, token.data(), token.size());
    buffer[token.size()] = '\0';
    value = std::strtod(buffer, nullptr);
  } else if (ec != std::errc()) {
    return Number::bad;
  }
  return std::isfinite(value) ? Number::ok : Number::non_finite;
}

bool parsed_integer(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, value);
  return !token.empty() && ec == std::errc() && ptr == last;
}

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }
std::string at_byte(std::size_t offset) { return "byte " + std::to_string(offset) + ": "; }

std::string quoted(std::string_view token) {
  constexpr std::size_t max_shown = 24;
  std::string out = "'";
  for (const char c : token.substr(0, max_shown))
    out += (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127) ? c : '?';
  if (token.size() > max_shown) out += "...";
  return out + "'";
}

/// Reads three coordinates from `tokens`; `where` prefixes the error message.
Expected<std::array<double, 3>> point_from(Tokens& tokens, const std::string& where) {
  std::array<double, 3> p{};
  for (double& x : p) {
    const std::string_view token = tokens.next();
    if (token.empty()) return make_error(ErrorCode::parse_error, where + "expected 3 coordinates");
    switch (parsed_double(token, x)) {
      case Number::ok: break;
      case Number::bad:
        return make_error(ErrorCode::parse_error, where + "expected a number, found " + quoted(token));
      case Number::non_finite:
        return make_error(ErrorCode::non_finite_coordinates,
                          where + "coordinate " + quoted(token) + " is not a finite number");
    }
  }
  return p;
}

Expected<void> check_vertex_limit(std::uint64_t count, const ReadOptions& options) {
  if (count > options.max_vertices)
    return make_error(ErrorCode::mesh_too_large, std::to_string(count) + " vertices, over the limit of " +
                                                     std::to_string(options.max_vertices));
  return {};
}

Expected<void> check_face_limit(std::uint64_t count, const ReadOptions& options) {
  if (count > options.max_faces)
    return make_error(ErrorCode::mesh_too_large, std::to_string(count) + " faces, over the limit of " +
                                                     std::to_string(options.max_faces));
  return {};
}

/// Adds a polygon, dropping those with fewer than 3 vertices (points, edges).
void add_polygon(PolygonSoup& soup, std::vector<std::size_t>&& polygon) {
  if (polygon.size() < 3) {
    ++soup.short_polygons_dropped;
    return;
  }
  soup.polygons.push_back(std::move(polygon));
}

std::size_t text_start(std::string_view bytes) {
  std::size_t start = 0;
  if (bytes.starts_with("\xEF\xBB\xBF")) start = 3;
  while (start < bytes.size() && (is_space(bytes[start]) || bytes[start] == '\n')) ++start;
  return start;
}

// ---------------------------------------------------------------------------
// OFF: "[ST][C][N][4][n]OFF", then "V F E", V vertex lines, F face lines.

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

// ---------------------------------------------------------------------------
// OBJ: "v x y z", "f a b c" with a, a/t, a//n, a/t/n and negative (relative)
// indices; every other statement (vt, vn, g, o, s, usemtl, l, ...) is ignored.

Expected<PolygonSoup> obj_soup(std::string_view text, const ReadOptions& options) {
  PolygonSoup soup;
  soup.format = MeshFormat::obj;
  Lines lines(text, 0, '#');
  std::string_view line;
  while (lines.next(line)) {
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

// ---------------------------------------------------------------------------
// PLY: header, then elements in header order; "vertex" gives x y z, "face" a
// list named vertex_indices or vertex_index; other elements are skipped.

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> ply_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::int8;
  if (name == "uchar" || name == "uint8") return PlyType::uint8;
  if (name == "short" || name == "int16") return PlyType::int16;
  if (name == "ushort" || name == "uint16") return PlyType::uint16;
  if (name == "int" || name == "int32") return PlyType::int32;
  if (name == "uint" || name == "uint32") return PlyType::uint32;
  if (name == "float" || name == "float32") return PlyType::float32;
  if (name == "double" || name == "float64") return PlyType::float64;
  return std::nullopt;
}

std::size_t ply_size(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8: return 1;
    case PlyType::int16:
    case PlyType::uint16: return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, little_endian, big_endian };

/// Reads PLY scalars one at a time from ASCII tokens or from binary bytes.
class PlyValues {
public:
  PlyValues(std::string_view bytes, std::size_t start, PlyEncoding encoding)
      : bytes_(bytes), pos_(start), encoding_(encoding), lines_(bytes, start, '\0'), tokens_("") {}

  Expected<double> next(PlyType type) {
    if (encoding_ == PlyEncoding::ascii) return next_ascii();
    return next_binary(type);
  }
  /// Bytes left, to bound declared counts before reserving.
  std::size_t remaining() const {
    // ASCII: the unread part of the current line counts too (plus its newline).
    return encoding_ == PlyEncoding::ascii ? lines_.remaining() + tokens_.rest().size() + 1 : bytes_.size() - pos_;
  }
  std::string where() const {
    return encoding_ == PlyEncoding::ascii ? at_line(lines_.line_number() + header_lines_) : at_byte(pos_);
  }
  void set_header_lines(std::size_t n) { header_lines_ = n; }

private:
  Expected<double> next_ascii() {
    std::string_view token = tokens_.next();
    while (token.empty()) {
      std::string_view line;
      if (!lines_.next(line)) return make_error(ErrorCode::parse_error, "unexpected end of file in PLY data");
      tokens_ = Tokens(line);
      token = tokens_.next();
    }
    double value = 0.0;
    switch (parsed_double(token, value)) {
      case Number::ok: return value;
      case Number::bad: return make_error(ErrorCode::parse_error, where() + "expected a number, found " + quoted(token));
      case Number::non_finite:
        return make_error(ErrorCode::non_finite_coordinates, where() + quoted(token) + " is not a finite number");
    }
    return value;
  }

  Expected<double> next_binary(PlyType type) {
    const std::size_t size = ply_size(type);
    if (bytes_.size() - pos_ < size)
      return make_error(ErrorCode::parse_error, at_byte(pos_) + "unexpected end of PLY data");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, size);
    if ((encoding_ == PlyEncoding::big_endian) != (std::endian::native == std::endian::big))
      std::reverse(raw, raw + size);
    pos_ += size;
    switch (type) {
      case PlyType::int8: return static_cast<double>(static_cast<std::int8_t>(raw[0]));
      case PlyType::uint8: return static_cast<double>(raw[0]);
      case PlyType::int16: return scalar<std::int16_t>(raw);
      case PlyType::uint16: return scalar<std::uint16_t>(raw);
      case PlyType::int32: return scalar<std::int32_t>(raw);
      case PlyType::uint32: return scalar<std::uint32_t>(raw);
      case PlyType::float32: return finite(scalar<float>(raw), size);
      case PlyType::float64: return finite(scalar<double>(raw), size);
    }
    return 0.0;
  }

  template <class T>
  static double scalar(const unsigned char* raw) {
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return static_cast<double>(value);
  }

  Expected<double> finite(double value, std::size_t size) const {
    if (!std::isfinite(value))
      return make_error(ErrorCode::non_finite_coordinates, at_byte(pos_ - size) + "value is not a finite number");
    return value;
  }

  std::string_view bytes_;
  std::size_t pos_;
  PlyEncoding encoding_;
  Lines lines_;
  Tokens tokens_;
  std::size_t header_lines_ = 0;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_start = 0;
  std::size_t lines = 0;
};

Expected<PlyHeader> ply_header(std::string_view bytes) {
  PlyHeader header;
  std::size_t pos = text_start(bytes);
  std::size_t line_number = 0;
  bool have_format = false;
  while (true) {
    if (pos >= bytes.size())
      return make_error(ErrorCode::parse_error, "PLY header has no 'end_header' line");
    const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
    const std::string_view line = trimmed(bytes.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    const std::string where = at_line(line_number);
    Tokens tokens(line);
    const std::string_view keyword = tokens.next();
    if (line_number == 1) {
      if (keyword != "ply") return make_error(ErrorCode::parse_error, where + "expected 'ply'");
      continue;
    }
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      const std::string_view encoding = tokens.next();
      if (encoding == "ascii") header.encoding = PlyEncoding::ascii;
      else if (encoding == "binary_little_endian") header.encoding = PlyEncoding::little_endian;
      else if (encoding == "binary_big_endian") header.encoding = PlyEncoding::big_endian;
      else return make_error(ErrorCode::parse_error, where + "unknown PLY format " + quoted(encoding));
      have_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(tokens.next());
      std::int64_t count = -1;
      const std::string_view count_token = tokens.next();
      if (element.name.empty() || !parsed_integer(count_token, count) || count < 0)
        return make_error(ErrorCode::parse_error, where + "expected 'element NAME COUNT'");
      element.count = static_cast<std::uint64_t>(count);
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty())
        return make_error(ErrorCode::parse_error, where + "property before any element");
      PlyProperty property;
      std::string_view type_name = tokens.next();
      if (type_name == "list") {
        property.is_list = true;
        const auto count_type = ply_type(tokens.next());
        if (!count_type || *count_type == PlyType::float32 || *count_type == PlyType::float64)
          return make_error(ErrorCode::parse_error, where + "a list count must have an integer type");
        property.count_type = *count_type;
        type_name = tokens.next();
      }
      const auto type = ply_type(type_name);
      if (!type) return make_error(ErrorCode::parse_error, where + "unknown PLY type " + quoted(type_name));
      property.type = *type;
      property.name = std::string(tokens.next());
      if (property.name.empty()) return make_error(ErrorCode::parse_error, where + "property without a name");
      header.elements.back().properties.push_back(std::move(property));
    } else {
      return make_error(ErrorCode::parse_error, where + "unexpected " + quoted(keyword) + " in the PLY header");
    }
  }
  if (!have_format) return make_error(ErrorCode::parse_error, "PLY header has no 'format' line");
  header.data_start = std::min(pos, bytes.size());
  header.lines = line_number;
  return header;
}

/// The least number of bytes one instance of `element` takes, to bound counts.
std::uint64_t minimum_element_bytes(const PlyElement& element, PlyEncoding encoding) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& p : element.properties)
    bytes += encoding == PlyEncoding::ascii ? 2 : ply_size(p.is_list ? p.count_type : p.type);
  return bytes;
}

Expected<std::size_t> ply_index(double value, std::size_t vertex_count, const std::string& where) {
  if (value != std::floor(value))
    return make_error(ErrorCode::parse_error, where + "vertex index is not an integer");
  if (value < 0 || value >= static_cast<double>(vertex_count))
    return make_error(ErrorCode::index_out_of_range, where + "vertex index " + std::to_string(static_cast<long long>(value)) +
                                                         " is outside 0.." + std::to_string(static_cast<long long>(vertex_count) - 1));
  return static_cast<std::size_t>(value);
}

Expected<PolygonSoup> ply_soup(std::string_view bytes, const ReadOptions& options) {
  auto header = ply_header(bytes);
  if (!header) return std::unexpected(header.error());
  PolygonSoup soup;
  soup.format = MeshFormat::ply;
  soup.binary = header->encoding != PlyEncoding::ascii;
  PlyValues values(bytes, header->data_start, header->encoding);
  values.set_header_lines(header->lines);

  const PlyElement* vertex_element = nullptr;
  const PlyElement* face_element = nullptr;
  for (const PlyElement& e : header->elements) {
    if (e.name == "vertex") vertex_element = &e;
    if (e.name == "face") face_element = &e;
  }
  if (vertex_element == nullptr) return make_error(ErrorCode::parse_error, "PLY header declares no vertex element");
  if (auto ok = check_vertex_limit(vertex_element->count, options); !ok) return std::unexpected(ok.error());
  if (face_element != nullptr)
    if (auto ok = check_face_limit(face_element->count, options); !ok) return std::unexpected(ok.error());

  // Faces may in principle precede vertices: indices are checked at the end.
  std::size_t declared_vertices = static_cast<std::size_t>(vertex_element->count);
  std::uint64_t minimum_total = 0;
  for (const PlyElement& e : header->elements) {
    const std::uint64_t each = minimum_element_bytes(e, header->encoding);
    if (each > 0 && e.count > (values.remaining() + 1) / each)
      return make_error(ErrorCode::parse_error, "PLY element '" + e.name + "' declares " + std::to_string(e.count) +
                                                    " entries, more than the " + std::to_string(values.remaining()) +
                                                    " data bytes can hold");
    minimum_total += each * e.count;
  }
  if (minimum_total > values.remaining() + 1)
    return make_error(ErrorCode::parse_error, "PLY header declares more data than the file holds");

  for (const PlyElement& element : header->elements) {
    const bool is_vertex = &element == vertex_element;
    const bool is_face = &element == face_element;
    std::array<int, 3> xyz{-1, -1, -1};
    int indices = -1;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const PlyProperty& p = element.properties[k];
      if (is_vertex && !p.is_list) {
        if (p.name == "x") xyz[0] = static_cast<int>(k);
        if (p.name == "y") xyz[1] = static_cast<int>(k);
        if (p.name == "z") xyz[2] = static_cast<int>(k);
      }
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = static_cast<int>(k);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      return make_error(ErrorCode::parse_error, "PLY vertex element lacks an x, y or z property");
    if (is_face && indices < 0)
      return make_error(ErrorCode::parse_error, "PLY face element has no vertex_indices list");
    if (is_vertex) soup.points.reserve(static_cast<std::size_t>(element.count));
    if (is_face) soup.polygons.reserve(static_cast<std::size_t>(element.count));
    if (element.properties.empty()) continue;

    for (std::uint64_t i = 0; i < element.count; ++i) {
      std::array<double, 3> point{};
      std::vector<std::size_t> polygon;
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& p = element.properties[k];
        if (p.is_list) {
          auto count = values.next(p.count_type);
          if (!count) return std::unexpected(count.error());
          const std::uint64_t item_bytes = header->encoding == PlyEncoding::ascii ? 2 : ply_size(p.type);
          if (*count < 0 || *count != std::floor(*count) ||
              *count > static_cast<double>(values.remaining() / item_bytes + 1))
            return make_error(ErrorCode::parse_error, values.where() + element.name + " " + std::to_string(i) +
                                                          ": list length " + std::to_string(*count) +
                                                          " is negative or longer than the remaining data");
          const bool keep = is_face && static_cast<int>(k) == indices;
          const auto n = static_cast<std::size_t>(*count);
          if (keep) polygon.reserve(n);
          for (std::size_t j = 0; j < n; ++j) {
            auto item = values.next(p.type);
            if (!item) return std::unexpected(item.error());
            if (!keep) continue;
            // Indices are range-checked once every vertex is known.
            if (*item != std::floor(*item) || *item < 0 || *item > 4294967295.0)
              return make_error(ErrorCode::index_out_of_range, values.where() + "face " + std::to_string(i) +
                                                                   ": vertex index " + std::to_string(*item) +
                                                                   " is not a valid index");
            polygon.push_back(static_cast<std::size_t>(*item));
          }
        } else {
          auto value = values.next(p.type);
          if (!value) return std::unexpected(value.error());
          if (is_vertex)
            for (int axis = 0; axis < 3; ++axis)
              if (xyz[static_cast<std::size_t>(axis)] == static_cast<int>(k)) point[static_cast<std::size_t>(axis)] = *value;
        }
      }
      if (is_vertex) soup.points.push_back(point);
      if (is_face) add_polygon(soup, std::move(polygon));
    }
  }
  for (std::size_t f = 0; f < soup.polygons.size(); ++f)
    for (const std::size_t v : soup.polygons[f])
      if (auto ok = ply_index(static_cast<double>(v), declared_vertices, "face " + std::to_string(f) + ": "); !ok)
        return std::unexpected(ok.error());
  if (face_element == nullptr) soup.warnings.push_back("PLY file has no face element");
  return soup;
}

// ---------------------------------------------------------------------------
// STL: triangles with their own copies of the corners; identical positions
// (exact match) are merged into one vertex to rebuild connectivity.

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

constexpr std::size_t stl_header_bytes = 84;
constexpr std::size_t stl_triangle_bytes = 50;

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
        switch (parsed_double(c, x)) {
          case Number::ok: break;
          case Number::bad:
            return make_error(ErrorCode::parse_error, at_line(tokens.line()) + "expected 3 coordinates, found " + quoted(c));
          case Number::non_finite:
            return make_error(ErrorCode::non_finite_coordinates,
                              at_line(tokens.line()) + "coordinate " + quoted(c) + " is not a finite number");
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

// ---------------------------------------------------------------------------
// Sniffing

bool starts_with_word(std::string_view text, std::string_view word) {
  return text.starts_with(word) && (text.size() == word.size() || is_space(text[word.size()]) || text[word.size()] == '\n');
}

/// OBJ has no magic: the first statement (after comments) must be an OBJ one.
bool looks_like_obj(std::string_view text) {
  Lines lines(text.substr(0, std::min<std::size_t>(text.size(), 1 << 16)), 0, '#');
  std::string_view line;
  if (!lines.next(line)) return false;
  const std::string_view keyword = Tokens(line).next();
  for (const std::string_view k : {"v", "f", "vt", "vn", "vp", "o", "g", "s", "l", "p", "mtllib", "usemtl"})
    if (keyword == k) return true;
  return false;
}

}  // namespace

std::optional<SniffedFormat> sniffed_format(std::string_view bytes) noexcept {
  if (is_exact_binary_stl(bytes)) return SniffedFormat{MeshFormat::stl, true};
  const std::string_view text = bytes.substr(text_start(bytes));
  if (starts_with_word(text, "ply")) {
    const std::size_t end = std::min(text.find("end_header"), text.size());
    const bool binary = text.substr(0, end).find("binary_") != std::string_view::npos;
    return SniffedFormat{MeshFormat::ply, binary};
  }
  if (starts_with_word(text, "solid")) return SniffedFormat{MeshFormat::stl, false};
  {
    Lines lines(text.substr(0, std::min<std::size_t>(text.size(), 4096)), 0, '#');
    std::string_view line;
    if (lines.next(line) && is_off_keyword(Tokens(line).next())) return SniffedFormat{MeshFormat::off, false};
  }
  if (looks_like_obj(text)) return SniffedFormat{MeshFormat::obj, false};
  return std::nullopt;
}

Expected<PolygonSoup> polygon_soup(std::string_view bytes, std::optional<MeshFormat> hint, const ReadOptions& options) {
  const auto sniffed = sniffed_format(bytes);
  std::optional<MeshFormat> format = sniffed ? std::optional(sniffed->format) : hint;
  if (!format) {
    std::string message = "the content is none of OFF, OBJ, PLY or STL";
    // Binary bytes are most often a binary STL of the wrong length (cut off,
    // or its count wrong): say what its header claims.
    const std::string_view head = bytes.substr(0, std::min<std::size_t>(bytes.size(), 512));
    if (bytes.size() >= stl_header_bytes && head.find('\0') != std::string_view::npos) {
      const std::uint64_t count = stl_declared_triangles(bytes);
      message += " (binary data; read as a binary STL, its header declares " + std::to_string(count) +
                 " triangles, which take " + std::to_string(stl_header_bytes + count * stl_triangle_bytes) +
                 " bytes, and it has " + std::to_string(bytes.size()) + ")";
    }
    return make_error(ErrorCode::unknown_format, message);
  }
  Expected<PolygonSoup> soup = make_error(ErrorCode::internal_error, "no parser ran");
  switch (*format) {
    case MeshFormat::off: soup = off_soup(bytes, options); break;
    case MeshFormat::obj: soup = obj_soup(bytes, options); break;
    case MeshFormat::ply: soup = ply_soup(bytes, options); break;
    case MeshFormat::stl:
      soup = (sniffed && !sniffed->binary) ? ascii_stl_soup(bytes, options) : binary_stl_soup(bytes, options);
      break;
  }
  if (soup && sniffed && hint && *hint != sniffed->format)
    soup->warnings.push_back("the content is " + std::string(to_string(sniffed->format)) + ", not " +
                             std::string(to_string(*hint)) + " as the name says");
  return soup;
}

}  // namespace topomatch::detail
