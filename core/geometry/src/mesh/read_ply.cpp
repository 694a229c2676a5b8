// PLY: header, then elements in header order; "vertex" gives x y z, "face" a
// list named vertex_indices or vertex_index; other elements are skipped.
#include "soup_parsers.hpp"
#include "soup_text.hpp"

#include <bit>

namespace topomatch::detail {

namespace {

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
    switch (const Number n = parsed_double(token, value)) {
      case Number::ok: return value;
      case Number::bad: return make_error(ErrorCode::parse_error, where() + "expected a number, found " + quoted(token));
      case Number::non_finite:
      case Number::out_of_range:
        return make_error(ErrorCode::non_finite_coordinates, where() + quoted(token) + number_problem(n));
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

/// Every element's declared count against the data bytes: each entry takes
/// at least minimum_element_bytes, so a count the file cannot hold is
/// refused before anything is reserved.
Expected<void> check_declared_sizes(const PlyHeader& header, std::uint64_t remaining) {
  std::uint64_t minimum_total = 0;
  for (const PlyElement& e : header.elements) {
    const std::uint64_t each = minimum_element_bytes(e, header.encoding);
    if (each > 0 && e.count > (remaining + 1) / each)
      return make_error(ErrorCode::parse_error, "PLY element '" + e.name + "' declares " + std::to_string(e.count) +
                                                    " entries, more than the " + std::to_string(remaining) +
                                                    " data bytes can hold");
    minimum_total += each * e.count;
  }
  if (minimum_total > remaining + 1)
    return make_error(ErrorCode::parse_error, "PLY header declares more data than the file holds");
  return {};
}

/// One list property of entry `i` of `element`: its length (bounded by the
/// data left), then its items, appended to `polygon` as vertex indices when
/// it is the face list (nullptr: read and skipped).
Expected<void> read_list(PlyValues& values, const PlyProperty& p, PlyEncoding encoding, const std::string& element,
                         std::uint64_t i, std::vector<std::size_t>* polygon) {
  auto count = values.next(p.count_type);
  if (!count) return std::unexpected(count.error());
  const std::uint64_t item_bytes = encoding == PlyEncoding::ascii ? 2 : ply_size(p.type);
  if (*count < 0 || *count != std::floor(*count) || *count > static_cast<double>(values.remaining() / item_bytes + 1))
    return make_error(ErrorCode::parse_error, values.where() + element + " " + std::to_string(i) + ": list length " +
                                                  std::to_string(*count) + " is negative or longer than the remaining data");
  const auto n = static_cast<std::size_t>(*count);
  if (polygon) polygon->reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    auto item = values.next(p.type);
    if (!item) return std::unexpected(item.error());
    if (!polygon) continue;
    // Indices are range-checked once every vertex is known.
    if (*item != std::floor(*item) || *item < 0 || *item > 4294967295.0)
      return make_error(ErrorCode::index_out_of_range, values.where() + "face " + std::to_string(i) + ": vertex index " +
                                                           std::to_string(*item) + " is not a valid index");
    polygon->push_back(static_cast<std::size_t>(*item));
  }
  return {};
}

}  // namespace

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
  if (auto ok = check_declared_sizes(*header, values.remaining()); !ok) return std::unexpected(ok.error());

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
      if (auto ok = parse_budget(options, i + 1); !ok) return std::unexpected(ok.error());
      std::array<double, 3> point{};
      std::vector<std::size_t> polygon;
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& p = element.properties[k];
        if (p.is_list) {
          const bool keep = is_face && static_cast<int>(k) == indices;
          if (auto ok = read_list(values, p, header->encoding, element.name, i, keep ? &polygon : nullptr); !ok)
            return std::unexpected(ok.error());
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

}  // namespace topomatch::detail
