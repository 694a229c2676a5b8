#include "topomatch/api/auth.hpp"

#include "topomatch/api/http_message.hpp"

namespace topomatch::api {

bool constant_time_equal(std::string_view a, std::string_view b) noexcept {
  // Compare over the longer length so neither content nor the shorter length
  // is revealed by an early exit; the volatile keeps the loop from being cut short.
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  volatile unsigned char diff = static_cast<unsigned char>(a.size() != b.size());
  for (std::size_t i = 0; i < n; ++i) {
    unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

Expected<void> admin_authorized(std::optional<std::string_view> authorization,
                                std::optional<std::string_view> admin_token) {
  if (!admin_token || admin_token->empty()) {
    return make_error(ErrorCode::forbidden, "admin endpoints are disabled: the server has no admin token");
  }
  if (!authorization) {
    return make_error(ErrorCode::unauthorized, "admin endpoints need 'Authorization: Bearer TOKEN'");
  }
  std::string_view value = *authorization;
  while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.remove_prefix(1);
  constexpr std::string_view scheme = "Bearer";
  if (value.size() <= scheme.size() || !iequals(value.substr(0, scheme.size()), scheme) ||
      (value[scheme.size()] != ' ' && value[scheme.size()] != '\t')) {
    return make_error(ErrorCode::unauthorized, "Authorization header is not a Bearer token");
  }
  value.remove_prefix(scheme.size());
  while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.remove_prefix(1);
  while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.remove_suffix(1);
  if (value.empty()) return make_error(ErrorCode::unauthorized, "empty Bearer token");
  if (!constant_time_equal(value, *admin_token)) {
    return make_error(ErrorCode::forbidden, "wrong admin token");
  }
  return {};
}

}  // namespace topomatch::api
