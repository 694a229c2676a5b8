#include "topomatch/match/shapedna_similarity.hpp"

#include <algorithm>
#include <cmath>

namespace topomatch {

double shapedna_distance(std::span<const float> a, std::span<const float> b) {
  const std::size_t n = std::min(a.size(), b.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (static_cast<double>(a[i]) - b[i]) / static_cast<double>(i + 1);
    sum += d * d;
  }
  return std::sqrt(sum);
}

double shapedna_similarity(const ShapeDnaDescriptor& a, const ShapeDnaDescriptor& b) {
  return std::exp(-shapedna_distance(a.eigenvalues, b.eigenvalues) / shapedna_scale);
}

}  // namespace topomatch
