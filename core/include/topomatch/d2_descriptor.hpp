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
  static constexpr std::uint32_t current_format_version = 1;
  std::uint32_t format_version = current_format_version;
  std::vector<float> histogram;  ///< `bins` numbers summing to 1
};

/// L1 distance between two histograms of equal size, in [0, 2].
double d2_distance(const D2Descriptor& a, const D2Descriptor& b);
/// 1 - d2_distance / 2, in [0, 1], so that higher is more similar like Sim_model.
double d2_similarity(const D2Descriptor& a, const D2Descriptor& b);

}  // namespace topomatch
