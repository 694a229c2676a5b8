#include "topomatch/api/query_string.hpp"

#include "topomatch/api/http_message.hpp"

#include <charconv>
#include <cmath>

namespace topomatch::api {

namespace {
int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Error bad(std::string_view name, std::string_view why) {
  return Error{ErrorCode::bad_parameter, "parameter '" + std::string(name) + "' " + std::string(why)};
}
}  // namespace

std::optional<std::string_view> Target::param(std::string_view name) const noexcept {
  for (auto it = query.rbegin(); it != query.rend(); ++it) {
    if (it->first == name) return std::string_view(it->second);
  }
  return std::nullopt;
}

std::optional<std::string> percent_decoded(std::string_view text, bool plus_is_space) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '%') {
      if (i + 2 >= text.size()) return std::nullopt;
      int hi = hex_value(text[i + 1]);
      int lo = hex_value(text[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
      if (c == '\0') return std::nullopt;
    } else if (c == '+' && plus_is_space) {
      c = ' ';
    } else if (c == '\0') {
      return std::nullopt;
    }
    out.push_back(c);
  }
  return out;
}

Expected<Target> parse_target(std::string_view target, const TargetLimits& limits) {
  if (target.empty() || target.front() != '/') {
    return make_error(ErrorCode::bad_parameter, "request target must start with '/'");
  }
  // A fragment never reaches a server from a conforming client; drop it if sent.
  if (auto hash = target.find('#'); hash != std::string_view::npos) target = target.substr(0, hash);
  Target result;
  auto question = target.find('?');
  // The path is routed as sent: a decoded one would let "/api%2Fv1%2Fadmin"
  // or "/api/v1/%61dmin" past a proxy rule on the raw prefix. No route needs
  // an escape, so none is accepted.
  const std::string_view path = target.substr(0, question);
  if (path.find('%') != std::string_view::npos)
    return make_error(ErrorCode::bad_parameter,
                      "request path has a %-escape: paths are routed as sent, and none needs one");
  if (path.find('\0') != std::string_view::npos) return make_error(ErrorCode::bad_parameter, "request path has a NUL");
  result.path = std::string(path);
  if (question == std::string_view::npos) return result;

  std::string_view rest = target.substr(question + 1);
  while (!rest.empty()) {
    auto amp = rest.find('&');
    std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view{} : rest.substr(amp + 1);
    if (pair.empty()) continue;
    if (result.query.size() >= limits.max_params) {
      return make_error(ErrorCode::bad_parameter,
                        "too many query parameters (limit " + std::to_string(limits.max_params) + ")");
    }
    auto eq = pair.find('=');
    auto key = percent_decoded(pair.substr(0, eq), true);
    auto value = percent_decoded(eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1), true);
    if (!key || !value) return make_error(ErrorCode::bad_parameter, "query string has a malformed %-escape");
    result.query.emplace_back(std::move(*key), std::move(*value));
  }
  return result;
}

Expected<std::int64_t> int_param(const Target& target, std::string_view name, std::int64_t fallback,
                                 std::int64_t min, std::int64_t max) {
  auto text = target.param(name);
  if (!text) return fallback;
  std::int64_t value = 0;
  auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc{} || end != text->data() + text->size() || text->empty()) {
    return std::unexpected(bad(name, "must be an integer"));
  }
  if (value < min || value > max) {
    return std::unexpected(bad(name, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]"));
  }
  return value;
}

Expected<double> double_param(const Target& target, std::string_view name, double fallback, double min,
                              double max) {
  auto text = target.param(name);
  if (!text) return fallback;
  double value = 0;
  auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc{} || end != text->data() + text->size() || text->empty() || !std::isfinite(value)) {
    return std::unexpected(bad(name, "must be a number"));
  }
  if (value < min || value > max) {
    return std::unexpected(bad(name, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]"));
  }
  return value;
}

Expected<bool> bool_param(const Target& target, std::string_view name, bool fallback) {
  auto text = target.param(name);
  if (!text) return fallback;
  for (std::string_view yes : {"", "1", "true", "yes", "on"}) {
    if (iequals(*text, yes)) return true;
  }
  for (std::string_view no : {"0", "false", "no", "off"}) {
    if (iequals(*text, no)) return false;
  }
  return std::unexpected(bad(name, "must be 1, true, yes or on, or 0, false, no or off"));
}

}  // namespace topomatch::api
