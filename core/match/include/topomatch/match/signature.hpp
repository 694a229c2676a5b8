// The matching-ready form of a descriptor, built once per stored model.
#pragma once

#include "topomatch/model/descriptor.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

/// Matching-ready compact form of a Descriptor: per kind, each point as
/// [g_norm, V_1..V_n] in one float array, so that ranking touches one block of
/// memory per model. Built once per stored model.
struct Signature {
  std::uint16_t bands = 0;
  std::vector<float> maxima;   ///< (1 + bands) floats per local maximum point
  std::vector<float> saddles;  ///< (1 + bands) floats per saddle point
  std::vector<std::uint32_t> maxima_points;   ///< index into Descriptor::points of each maximum
  std::vector<std::uint32_t> saddle_points;   ///< index into Descriptor::points of each saddle

  std::size_t maximum_count() const noexcept { return maxima_points.size(); }
  std::size_t saddle_count() const noexcept { return saddle_points.size(); }
  /// Bytes held, for the snapshot's memory accounting.
  std::size_t memory_bytes() const noexcept;
};

Signature signature(const Descriptor& descriptor);

}  // namespace topomatch
