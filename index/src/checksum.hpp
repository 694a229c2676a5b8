// A 64-bit checksum of a byte stream, for the index's own files (the
// prefilter's graph, the diffusion graph): it detects a torn or damaged file.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace topomatch::index {

/// A 64-bit checksum of a byte stream (not cryptographic: it detects a torn
/// or damaged file, which is all the header needs). Words (at offsets that
/// are multiples of 8) are mixed with a multiply and a rotation; the tail
/// byte by byte. add() takes the bytes in pieces of any size.
class Checksum {
public:
  void add(const char* p, std::size_t n) noexcept {
    while (n > 0 && pending_ > 0) {
      word_[pending_++] = *p++;
      --n;
      if (pending_ == 8) {
        mix(word_);
        pending_ = 0;
      }
    }
    for (; n >= 8; n -= 8, p += 8) mix(p);
    for (; n > 0; --n) word_[pending_++] = *p++;
  }
  std::uint64_t value() const noexcept {
    std::uint64_t h = h_;
    for (std::size_t i = 0; i < pending_; ++i) h = (h ^ static_cast<unsigned char>(word_[i])) * 0x100000001b3ULL;
    return h ^ (h >> 31);
  }

private:
  void mix(const char* p) noexcept {
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    h_ = std::rotl((h_ ^ w) * 0xff51afd7ed558ccdULL, 29);
  }
  std::uint64_t h_ = 0x9e3779b97f4a7c15ULL;
  char word_[8]{};
  std::size_t pending_ = 0;
};

}  // namespace topomatch::index
