// Internal: the text helpers that the OFF, OBJ, PLY (ASCII) and STL (ASCII)
// parsers share: tokens and lines without allocating, numbers that must be
// finite, the limits every parser checks before it reserves anything, and
// error prefixes that name the line or byte.
#pragma once

#include "polygon_soup.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace topomatch::detail {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trimmed(std::string_view s) {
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

/// A parsed coordinate: ok, not a number, infinite or NaN (or overflowing),
/// or beyond a double's range in a token too long to tell which way.
enum class Number { ok, bad, non_finite, out_of_range };

/// How a refused coordinate is described after its quoted token.
inline const char* number_problem(Number n) {
  return n == Number::out_of_range ? " is out of the range of a double" : " is not a finite number";
}

inline Number parsed_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return Number::bad;
  const char* first = token.data();
  const char* last = first + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return Number::bad;
  if (ec == std::errc::result_out_of_range) {
    // from_chars does not say whether it overflowed or underflowed; strtod
    // does, on a token short enough to copy (a longer one is out of range
    // either way, and said so).
    char buffer[64];
    if (token.size() >= sizeof buffer) return Number::out_of_range;
    std::memcpy(buffer, token.data(), token.size());
    buffer[token.size()] = '\0';
    value = std::strtod(buffer, nullptr);
  } else if (ec != std::errc()) {
    return Number::bad;
  }
  return std::isfinite(value) ? Number::ok : Number::non_finite;
}

inline bool parsed_integer(std::string_view token, std::int64_t& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), last, value);
  return !token.empty() && ec == std::errc() && ptr == last;
}

inline std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }
inline std::string at_byte(std::size_t offset) { return "byte " + std::to_string(offset) + ": "; }

inline std::string quoted(std::string_view token) {
  constexpr std::size_t max_shown = 24;
  std::string out = "'";
  for (const char c : token.substr(0, max_shown))
    out += (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127) ? c : '?';
  if (token.size() > max_shown) out += "...";
  return out + "'";
}

/// Reads three coordinates from `tokens`; `where` prefixes the error message.
inline Expected<std::array<double, 3>> point_from(Tokens& tokens, const std::string& where) {
  std::array<double, 3> p{};
  for (double& x : p) {
    const std::string_view token = tokens.next();
    if (token.empty()) return make_error(ErrorCode::parse_error, where + "expected 3 coordinates");
    switch (const Number n = parsed_double(token, x)) {
      case Number::ok: break;
      case Number::bad:
        return make_error(ErrorCode::parse_error, where + "expected a number, found " + quoted(token));
      case Number::non_finite:
      case Number::out_of_range:
        return make_error(ErrorCode::non_finite_coordinates, where + "coordinate " + quoted(token) + number_problem(n));
    }
  }
  return p;
}

inline Expected<void> check_vertex_limit(std::uint64_t count, const ReadOptions& options) {
  if (count > options.max_vertices)
    return make_error(ErrorCode::mesh_too_large, std::to_string(count) + " vertices, over the limit of " +
                                                     std::to_string(options.max_vertices));
  return {};
}

inline Expected<void> check_face_limit(std::uint64_t count, const ReadOptions& options) {
  if (count > options.max_faces)
    return make_error(ErrorCode::mesh_too_large, std::to_string(count) + " faces, over the limit of " +
                                                     std::to_string(options.max_faces));
  return {};
}

/// Adds a polygon, dropping those with fewer than 3 vertices (points, edges).
inline void add_polygon(PolygonSoup& soup, std::vector<std::size_t>&& polygon) {
  if (polygon.size() < 3) {
    ++soup.short_polygons_dropped;
    return;
  }
  soup.polygons.push_back(std::move(polygon));
}

inline std::size_t text_start(std::string_view bytes) {
  std::size_t start = 0;
  if (bytes.starts_with("\xEF\xBB\xBF")) start = 3;
  while (start < bytes.size() && (is_space(bytes[start]) || bytes[start] == '\n')) ++start;
  return start;
}

}  // namespace topomatch::detail
