// The D2 shape distribution of Osada, Funkhouser, Chazelle and Dobkin (2001),
// the geometry-based baseline of the paper's Figure 4 (section 5.1): the
// histogram of Euclidean distances between random surface points. Points are
// drawn with probability proportional to triangle area; distances are divided
// by their mean, which removes scale; the histogram covers [0, 4) mean
// distances and the rare longer ones fall in the last bin. The random source
// is our own xoshiro256** seeded by splitmix64, so the histogram is the same
// on every platform and standard library for a given seed.
#include "topomatch/descriptor/describe_d2.hpp"

#include "face_triangles.hpp"
#include "topomatch/mesh/mesh.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

namespace topomatch {

namespace {

constexpr double range_in_means = 4.0;

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Xoshiro256 {
public:
  explicit Xoshiro256(std::uint64_t seed) {
    for (auto& word : s_) word = splitmix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace

Expected<D2Descriptor> describe_d2(const Mesh& mesh, const D2Options& options) {
  if (options.bins == 0 || options.pairs == 0)
    return make_error(ErrorCode::bad_parameter, "D2 needs at least one bin and one point pair");
  // Triangles of positive area only, each with the area up to and including it.
  std::vector<detail::Triangle> triangles;
  std::vector<double> cumulative;
  double total_area = 0.0;
  for (const detail::Triangle& t : detail::face_triangles(mesh)) {
    const double area = detail::area_of(t);
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    total_area += area;
    triangles.push_back(t);
    cumulative.push_back(total_area);
  }
  if (triangles.empty())
    return make_error(ErrorCode::descriptor_failed, "D2: the mesh has no triangle of positive area");

  Xoshiro256 rng(options.seed);
  auto sample = [&]() {
    const double target = rng.unit() * total_area;
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
    if (it == cumulative.end()) --it;
    const detail::Triangle& t = triangles[static_cast<std::size_t>(it - cumulative.begin())];
    const double r1 = std::sqrt(rng.unit()), r2 = rng.unit();
    const double wa = 1.0 - r1, wb = r1 * (1.0 - r2), wc = r1 * r2;
    return std::array<double, 3>{wa * t.a[0] + wb * t.b[0] + wc * t.c[0], wa * t.a[1] + wb * t.b[1] + wc * t.c[1],
                                 wa * t.a[2] + wb * t.b[2] + wc * t.c[2]};
  };

  std::vector<double> distances(options.pairs);
  double sum = 0.0;
  for (auto& d : distances) {
    const auto p = sample(), q = sample();
    d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    sum += d;
  }
  const double mean = sum / static_cast<double>(distances.size());
  if (!(mean > 0.0))
    return make_error(ErrorCode::descriptor_failed, "D2: every sampled distance is zero");

  D2Descriptor out;
  std::vector<double> counts(options.bins, 0.0);
  const double bin_of_unit = static_cast<double>(options.bins) / (range_in_means * mean);
  for (const double d : distances) {
    const auto bin = std::min<std::size_t>(options.bins - 1, static_cast<std::size_t>(d * bin_of_unit));
    counts[bin] += 1.0;
  }
  out.histogram.resize(options.bins);
  for (std::size_t i = 0; i < counts.size(); ++i)
    out.histogram[i] = static_cast<float>(counts[i] / static_cast<double>(distances.size()));
  return out;
}

}  // namespace topomatch
