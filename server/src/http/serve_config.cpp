#include "serve_config.hpp"

#include <algorithm>

namespace topomatch::http {

std::size_t default_max_connections(std::uint64_t descriptor_limit) {
  const std::uint64_t reserve = std::max<std::uint64_t>(32, descriptor_limit / 4);
  if (descriptor_limit <= reserve) return 1;
  return static_cast<std::size_t>(std::min<std::uint64_t>(descriptor_limit - reserve, std::uint64_t{1} << 24));
}

}  // namespace topomatch::http
