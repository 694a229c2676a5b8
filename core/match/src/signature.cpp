#include "topomatch/match/signature.hpp"

#include <algorithm>
#include <cassert>

namespace topomatch {
namespace {

/// [g_norm, V_1..V_n] with V scaled to unit sum (docs/method.md, "Matching").
void append_point(std::vector<float>& out, const TopoPoint& p, std::size_t bands) {
  out.push_back(static_cast<float>(std::clamp(p.g_norm, 0.0, 1.0)));
  double sum = 0.0;
  for (std::size_t i = 0; i < bands; ++i) sum += std::max(0.0, i < p.curvature.size() ? p.curvature[i] : 0.0);
  // A point whose bands are all zero keeps a zero vector: its distance to any
  // distribution is then at most 1/sqrt(2), still inside the bound.
  const double scale = sum > 0.0 ? 1.0 / sum : 0.0;
  for (std::size_t i = 0; i < bands; ++i) {
    const double x = i < p.curvature.size() ? std::max(0.0, p.curvature[i]) : 0.0;
    out.push_back(static_cast<float>(x * scale));
  }
}

}  // namespace

std::size_t Signature::memory_bytes() const noexcept {
  return sizeof(*this) + maxima.capacity() * sizeof(float) + saddles.capacity() * sizeof(float) +
         (maxima_points.capacity() + saddle_points.capacity()) * sizeof(std::uint32_t);
}

Signature signature(const Descriptor& descriptor) {
  Signature s;
  const std::size_t bands = static_cast<std::size_t>(std::max(0, descriptor.options.bands));
  assert(bands <= 0xffff);
  s.bands = static_cast<std::uint16_t>(bands);
  for (std::size_t i = 0; i < descriptor.points.size(); ++i) {
    const TopoPoint& p = descriptor.points[i];
    if (p.kind == PointKind::maximum) {
      append_point(s.maxima, p, bands);
      s.maxima_points.push_back(static_cast<std::uint32_t>(i));
    } else {
      append_point(s.saddles, p, bands);
      s.saddle_points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return s;
}

}  // namespace topomatch
