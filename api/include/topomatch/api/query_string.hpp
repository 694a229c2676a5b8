// The request target split into a decoded path and query parameters, and typed
// readers for the parameters. Safe on untrusted input: malformed escapes are a
// bad_parameter error, never undefined behaviour.
#pragma once

#include "topomatch/base/error.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace topomatch::api {

/// `target` = path["?" query]. The path as sent (never decoded, so that what
/// is routed is what a proxy in front saw); the query percent-decoded, '+' a space.
struct Target {
  std::string path;
  std::vector<std::pair<std::string, std::string>> query;  ///< in order, duplicates kept

  /// The last value of parameter `name`, or nullopt when absent.
  std::optional<std::string_view> param(std::string_view name) const noexcept;
};

/// Limits on what parse_target accepts, so a hostile target costs bounded work.
struct TargetLimits {
  std::size_t max_params = 64;
};

/// Splits `target` and decodes its query. Errors: bad_parameter for a path that
/// does not start with '/' or holds any %-escape or NUL, a bad %-escape or a
/// decoded NUL in the query, or more than max_params parameters.
Expected<Target> parse_target(std::string_view target, const TargetLimits& limits = {});

/// Decodes %XX escapes (and '+' as space when `plus_is_space`); nullopt on a bad escape or NUL.
std::optional<std::string> percent_decoded(std::string_view text, bool plus_is_space);

/// Parameter `name` as an integer in [min, max]; `fallback` when absent.
/// Error bad_parameter naming the parameter when malformed or out of range.
Expected<std::int64_t> int_param(const Target& target, std::string_view name, std::int64_t fallback,
                                 std::int64_t min, std::int64_t max);
/// Parameter `name` as a finite number in [min, max]; `fallback` when absent.
Expected<double> double_param(const Target& target, std::string_view name, double fallback, double min,
                              double max);
/// Parameter `name` as a flag: "1", "true", "yes", "on" / "0", "false", "no", "off", "" (= true).
Expected<bool> bool_param(const Target& target, std::string_view name, bool fallback);

}  // namespace topomatch::api
