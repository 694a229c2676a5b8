// Synthetic collections for scale tests and bench_scale: many models made by
// perturbing the descriptors of a few real (extracted) ones, so that recall,
// latency and memory can be measured at sizes nobody can extract here.
//
// A synthetic class is one base model moved by a class offset; its members
// are that plus a smaller member offset. Offsets act where deformation and
// body proportions act: a smooth multiplicative change of the eigenvalues
// (a low-order polynomial in log lambda_i, as a change of proportions gives)
// plus small independent noise, and additive noise on the log HKS quantiles
// and point signatures. docs/scaling.md compares the spread this gives with
// the real sets'.
#pragma once

#include "topomatch/base/sha256.hpp"
#include "topomatch/storage/store.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace topomatch::testing {

struct Spread {
  double class_offset = 0.05;   ///< std of the smooth log-eigenvalue change of a class
  double member_offset = 0.02;  ///< of a member within its class
  double noise = 0.004;         ///< independent per-value noise
  /// How much farther apart a class's members are in the affine copy: two
  /// poses of a TOSCA class are about 4 times as far there (0.72 against
  /// 0.18, docs/evaluation.md).
  double affine_member = 4.0;
};

/// `base` moved by a class offset (seeded by class_seed) and a member offset
/// (member_seed); the eigenvalues stay positive and ascending.
inline SpectralDescriptor perturbed_spectral(const SpectralDescriptor& base, std::uint64_t class_seed,
                                             std::uint64_t member_seed, const Spread& spread = {}) {
  std::mt19937_64 class_rng(class_seed * 0x9e3779b97f4a7c15ULL + 1);
  std::mt19937_64 member_rng(member_seed * 0xd1b54a32d192ed03ULL + 7);
  std::normal_distribution<double> unit(0.0, 1.0);
  double c[3], m[3];
  for (auto& x : c) x = unit(class_rng) * spread.class_offset;
  for (auto& x : m) x = unit(member_rng) * spread.member_offset;
  SpectralDescriptor out = base;
  const double n = static_cast<double>(std::max<std::size_t>(1, out.eigenvalues.size()));
  for (std::size_t i = 0; i < out.eigenvalues.size(); ++i) {
    const double t = static_cast<double>(i) / n;
    const double shift = (c[0] + m[0]) + (c[1] + m[1]) * t + (c[2] + m[2]) * t * t + unit(member_rng) * spread.noise;
    out.eigenvalues[i] = static_cast<float>(out.eigenvalues[i] * std::exp(shift));
  }
  std::sort(out.eigenvalues.begin(), out.eigenvalues.end());
  for (auto& h : out.hks_distribution)
    h = static_cast<float>(h + (c[0] + m[0]) * 0.5 + unit(member_rng) * spread.noise * 4);
  for (std::size_t t = 0; t + 1 < out.hks_distribution.size(); ++t)  // quantiles ascend within each time
    if ((t + 1) % hks_quantiles != 0) out.hks_distribution[t + 1] = std::max(out.hks_distribution[t + 1], out.hks_distribution[t]);
  for (auto& point : out.point_hks)
    for (auto& v : point) v = static_cast<float>(v + unit(member_rng) * spread.member_offset);
  // The affine copy moves the same way, its members spread affine_member
  // times as far: whitening depends on the pose (docs/method.md).
  if (!out.affine_eigenvalues.empty()) {
    double am[3];
    for (auto& x : am) x = unit(member_rng) * spread.member_offset * spread.affine_member;
    const double na = static_cast<double>(out.affine_eigenvalues.size());
    for (std::size_t i = 0; i < out.affine_eigenvalues.size(); ++i) {
      const double t = static_cast<double>(i) / na;
      const double shift = (c[0] + am[0]) + (c[1] + am[1]) * t + (c[2] + am[2]) * t * t + unit(member_rng) * spread.noise;
      out.affine_eigenvalues[i] = static_cast<float>(out.affine_eigenvalues[i] * std::exp(shift));
    }
    std::sort(out.affine_eigenvalues.begin(), out.affine_eigenvalues.end());
    auto& hks = out.affine_hks_distribution;
    for (auto& h : hks) h = static_cast<float>(h + (c[0] + am[0]) * 0.5 + unit(member_rng) * spread.noise * 4);
    for (std::size_t t = 0; t + 1 < hks.size(); ++t)
      if ((t + 1) % hks_quantiles != 0) hks[t + 1] = std::max(hks[t + 1], hks[t]);
  }
  return out;
}

/// A stored model of the synthetic collection: base's topological points and
/// ShapeDNA, the perturbed spectral descriptor, and as its mesh a few unique
/// bytes (a synthetic model has no mesh; reindex cannot rebuild it).
inline storage::NewModel synthetic_scale_model(const storage::NewModel& base, std::uint64_t class_id, std::uint64_t member,
                                      const Spread& spread = {}) {
  storage::NewModel m;
  m.name = "synthetic_" + std::to_string(class_id) + "_" + std::to_string(member) + ".off";
  m.label = (base.label ? *base.label : std::string("model")) + "~" + std::to_string(class_id);
  m.metadata = R"({"synthetic": true})";
  m.mesh_bytes = "OFF\n# synthetic " + std::to_string(class_id) + " " + std::to_string(member) + "\n0 0 0\n";
  m.sha256 = sha256_hex(std::as_bytes(std::span(m.mesh_bytes.data(), m.mesh_bytes.size())));
  m.report = base.report;
  m.topo = base.topo;
  m.d2 = base.d2;
  m.shapedna = base.shapedna;
  if (base.spectral) {
    m.spectral = perturbed_spectral(*base.spectral, class_id, class_id * 1000003 + member, spread);
    if (m.shapedna) {
      const std::size_t n = std::min(m.shapedna->eigenvalues.size(), m.spectral->eigenvalues.size());
      std::copy_n(m.spectral->eigenvalues.begin(), n, m.shapedna->eigenvalues.begin());
    }
  }
  return m;
}

}  // namespace topomatch::testing
