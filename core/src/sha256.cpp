#include "topomatch/sha256.hpp"
#include "not_implemented.hpp"

namespace topomatch {
std::array<std::uint8_t, 32> sha256(std::span<const std::byte>) noexcept { return {}; }
std::string sha256_hex(std::span<const std::byte>) { TOPOMATCH_TODO_IMPL("sha256_hex"); }
}  // namespace topomatch
