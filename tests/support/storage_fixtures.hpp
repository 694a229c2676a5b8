// Synthetic descriptors and models for the storage tests: they need no mesh
// extraction, so the store is tested on its own.
#pragma once

#include "topomatch/base/sha256.hpp"
#include "topomatch/storage/store.hpp"

#include <cstdint>
#include <string>

namespace topomatch::storage::testing {

/// A descriptor with `maxima` + `saddles` points whose numbers all depend on `seed`.
inline Descriptor synthetic_descriptor(std::uint32_t seed, int maxima = 5, int saddles = 3, int bands = 20) {
  Descriptor d;
  d.options.bands = bands;
  d.mesh.vertices = 1000 + seed;
  d.mesh.faces = 2000 + 2 * seed;
  d.mesh.warnings = {"synthetic"};
  d.diameter = 1.5 + seed;
  d.g_min = 0.25;
  d.g_max = 4.0 + seed;
  d.g_evaluations = 17;
  d.timings = {{"lsd", 1.25}, {"curvature", 2.5}};
  for (int i = 0; i < maxima + saddles; ++i) {
    TopoPoint p;
    p.kind = i < maxima ? PointKind::maximum : PointKind::saddle;
    p.vertex = seed * 100 + static_cast<std::uint32_t>(i);
    p.position = {0.1 * i, -0.2 * seed, 3.0};
    p.g_norm = static_cast<double>((seed * 7 + static_cast<std::uint32_t>(i) * 3) % 11) / 10.0;
    for (int b = 0; b < bands; ++b) p.curvature.push_back(static_cast<double>((seed + i + b) % 5) / 4.0);
    d.points.push_back(std::move(p));
  }
  return d;
}

inline D2Descriptor synthetic_d2(std::uint32_t seed, std::uint32_t bins = 64) {
  D2Descriptor d;
  for (std::uint32_t i = 0; i < bins; ++i) d.histogram.push_back(static_cast<float>((seed + i) % 7 + 1));
  float sum = 0;
  for (float v : d.histogram) sum += v;
  for (float& v : d.histogram) v /= sum;
  return d;
}

/// A model whose bytes (and so sha256) differ per seed.
inline NewModel synthetic_model(std::uint32_t seed, std::optional<std::string> label = std::nullopt) {
  NewModel m;
  m.name = "model_" + std::to_string(seed) + ".off";
  m.label = std::move(label);
  m.metadata = R"({"seed": )" + std::to_string(seed) + "}";
  m.mesh_bytes = "OFF\n# synthetic " + std::to_string(seed) + "\n";
  m.sha256 = sha256_hex(std::as_bytes(std::span(m.mesh_bytes.data(), m.mesh_bytes.size())));
  m.topo = synthetic_descriptor(seed);
  m.report = m.topo.mesh;
  m.d2 = synthetic_d2(seed);
  return m;
}

}  // namespace topomatch::storage::testing
