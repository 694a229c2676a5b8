// SHA-256 of a byte string (FIPS 180-4): identity of uploaded files for
// de-duplication and the evaluation cache.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace topomatch {

std::array<std::uint8_t, 32> sha256(std::span<const std::byte> bytes) noexcept;
/// Lower-case hex of sha256(bytes), 64 characters.
std::string sha256_hex(std::span<const std::byte> bytes);

}  // namespace topomatch
