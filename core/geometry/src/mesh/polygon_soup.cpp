// A mesh file to a polygon soup: the format sniffed from the bytes (the name
// only a hint), then its parser (read_off.cpp, read_obj.cpp, read_ply.cpp,
// read_stl.cpp). Every parser reads untrusted bytes: counts declared in a header are
// checked against the bytes that remain before anything is reserved, loops are
// bounded by the input size, and errors name the line (ASCII) or the byte
// offset (binary) where the content went wrong.
#include "polygon_soup.hpp"

#include "soup_parsers.hpp"
#include "soup_text.hpp"

namespace topomatch::detail {
namespace {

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

/// Formats people upload that are not meshes topomatch reads, by their magic
/// bytes: named, so that a refusal says what the file is.
std::optional<std::string_view> known_other_format(std::string_view bytes) {
  if (bytes.starts_with("glTF")) return "a binary glTF (.glb) file";
  if (bytes.starts_with(std::string_view("PK\x03\x04", 4)))
    return "a ZIP archive (a .zip, or a .3mf, which is one)";
  if (bytes.starts_with(std::string_view("\x1f\x8b", 2))) return "gzip-compressed (.gz): decompress it first";
  if (bytes.starts_with(std::string_view("\xfd" "7zXZ", 6))) return "xz-compressed (.xz): decompress it first";
  if (bytes.starts_with("Kaydara FBX Binary")) return "an FBX file";
  return std::nullopt;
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
    if (const auto other = known_other_format(bytes))
      return make_error(ErrorCode::unknown_format, "the content is " + std::string(*other) +
                                                       ", which topomatch does not read: it reads OFF, OBJ, PLY and STL");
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
