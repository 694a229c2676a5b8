#include "topomatch/match/d2_similarity.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace topomatch {

double d2_distance(const D2Descriptor& a, const D2Descriptor& b) {
  assert(a.histogram.size() == b.histogram.size());
  const std::size_t n = std::min(a.histogram.size(), b.histogram.size());
  double l1 = 0.0;
  for (std::size_t i = 0; i < n; ++i) l1 += std::fabs(static_cast<double>(a.histogram[i]) - b.histogram[i]);
  return std::min(2.0, l1);
}

double d2_similarity(const D2Descriptor& a, const D2Descriptor& b) {
  return std::clamp(1.0 - d2_distance(a, b) / 2.0, 0.0, 1.0);
}

}  // namespace topomatch
