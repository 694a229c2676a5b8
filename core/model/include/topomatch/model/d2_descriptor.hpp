// Plain value types of the D2 baseline.
#pragma once

#include <cstdint>
#include <vector>

namespace topomatch {

struct D2Options {
  std::uint32_t pairs = 1u << 16;  ///< random point pairs sampled
  std::uint32_t bins = 64;         ///< histogram bins
  std::uint64_t seed = 1;
};

struct D2Descriptor {
  static constexpr std::uint32_t current_format_version = 2;
  std::uint32_t format_version = current_format_version;
  std::vector<float> histogram;  ///< `bins` numbers summing to 1
};

}  // namespace topomatch
