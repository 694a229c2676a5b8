// libFuzzer target for the request-line and header parsers of api/ that run
// before any handler: the request target (api/query_string.hpp: path and query
// split, %-decoding, the typed parameter readers), media types
// (api/media_type.hpp: Content-Type and Content-Disposition values) and the
// Authorization check (api/auth.hpp). The input is used as each of those
// strings. Checks their documented promises; no crash, hang or throw.
#include "topomatch/api/auth.hpp"
#include "topomatch/api/media_type.hpp"
#include "topomatch/api/query_string.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}

/// Every byte as %XX: percent_decoded must give `text` back.
std::string fully_escaped(std::string_view text) {
  static constexpr char hex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    out += '%';
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace topomatch::api;
  const std::string_view input(reinterpret_cast<const char*>(data), size);

  TargetLimits limits;
  limits.max_params = 8;
  const auto target = parse_target(input, limits);
  if (!target) {
    check(target.error().code == topomatch::ErrorCode::bad_parameter && !target.error().message.empty());
  } else {
    check(!target->path.empty() && target->path.front() == '/');
    check(target->path.find('\0') == std::string::npos);
    check(target->query.size() <= limits.max_params);
    for (const auto& [key, value] : target->query) {
      check(key.find('\0') == std::string::npos && value.find('\0') == std::string::npos);
      check(percent_decoded(fully_escaped(key), false) == key);
      check(target->param(key).has_value());
      const auto i = int_param(*target, key, 7, -5, 1000);
      check(!i || (*i >= -5 && *i <= 1000));
      const auto d = double_param(*target, key, 0.5, 0.0, 1.0);
      check(!d || (std::isfinite(*d) && *d >= 0.0 && *d <= 1.0));
      const auto b = bool_param(*target, key, false);
      if (!i) check(i.error().code == topomatch::ErrorCode::bad_parameter && !i.error().message.empty());
      if (!d) check(d.error().code == topomatch::ErrorCode::bad_parameter && !d.error().message.empty());
      if (!b) check(b.error().code == topomatch::ErrorCode::bad_parameter && !b.error().message.empty());
    }
  }
  for (bool plus : {false, true}) {
    const auto decoded = percent_decoded(input, plus);
    if (decoded) check(decoded->size() <= input.size() && decoded->find('\0') == std::string::npos);
  }

  if (const auto media = parsed_media_type(input)) {
    check(media->params.size() <= 16);
    for (const auto& [key, value] : media->params) check(media->param(key).has_value());
  }
  (void)mesh_format_from_content_type(input);

  const auto admin = admin_authorized(input, std::string_view("secret-token"));
  if (input == "Bearer secret-token") check(admin.has_value());
  if (admin) check(input.find("secret-token") != std::string_view::npos);
  if (!admin) {
    const auto code = admin.error().code;
    check(code == topomatch::ErrorCode::unauthorized || code == topomatch::ErrorCode::forbidden);
  }
  check(!admin_authorized(input, std::nullopt));
  return 0;
}
