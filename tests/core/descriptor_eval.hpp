// Scoring topological points against a generated creature's ground truth, the
// way Table 3 of the paper counts them: captured, incorrect, missing, redundant.
#pragma once

#include "topomatch/descriptor.hpp"
#include "topomatch/geodesic_distance.hpp"
#include "topomatch/shapes.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace topomatch::testing {

/// Which truth features must be found, and how near (docs/method.md):
/// - every limb tip needs a local maximum point within `tip_tol` x its
///   limb length (geodesic);
/// - every junction needs a saddle within `junction_tolerance` x its limb
///   length, except the junctions of the limb holding the sweep's source and
///   of the limb holding the global maximum of f (the target): the waterfront
///   does not split entering the first limb nor the last;
/// - a point is redundant when it is near a feature another point already
///   captured, incorrect when it is near none.
struct Table3 {
  int total = 0;       ///< truth features that must be found
  int captured = 0;    ///< points registered near a required feature (first per feature)
  int incorrect = 0;
  int missing = 0;
  int redundant = 0;
  int tips = 0, tips_found = 0;
  int junctions = 0, junctions_found = 0;
  void add(const Table3& o) {
    total += o.total, captured += o.captured, incorrect += o.incorrect, missing += o.missing, redundant += o.redundant;
    tips += o.tips, tips_found += o.tips_found, junctions += o.junctions, junctions_found += o.junctions_found;
  }
};


inline Table3 score(const Mesh& mesh, const ShapeTruth& truth, const Descriptor& d, double tip_tol, double junction_tol) {
  const MeshGraph g = mesh_graph(mesh);
  const DijkstraDistance solver(g);
  struct Feature {
    PointKind kind;
    std::vector<double> dist;
    double tolerance;
    bool required;
    bool found = false;
  };
  std::vector<Feature> features;
  // The sweep's source and target are the two points registered with f = 0
  // and f = diameter; find them by their distance from each tip instead.
  std::vector<std::vector<double>> tip_dist;
  for (const auto& t : truth.tips) tip_dist.push_back(solver.distances(t.vertex));
  auto limb_holds = [&](int limb, std::uint32_t v) {
    for (std::size_t i = 0; i < truth.tips.size(); ++i) {
      if (truth.tips[i].limb == limb && tip_dist[i][v] < truth.tips[i].limb_length) return true;
    }
    return false;
  };
  // The two diameter ends are the maxima with the largest mutual distance;
  // the descriptor registers both, with infinite persistence.
  std::uint32_t source = 0, target = 0;
  {
    double best = -1;
    std::vector<std::uint32_t> maxima;
    for (const auto& p : d.points)
      if (p.kind == PointKind::maximum) maxima.push_back(p.vertex);
    for (auto a : maxima) {
      const auto da = solver.distances(a);
      for (auto b : maxima)
        if (da[b] > best) best = da[b], source = a, target = b;
    }
  }
  for (std::size_t i = 0; i < truth.tips.size(); ++i) {
    features.push_back({PointKind::maximum, tip_dist[i], tip_tol * truth.tips[i].limb_length, true});
  }
  for (const auto& j : truth.junctions) {
    const bool exempt = limb_holds(j.limb, source) || limb_holds(j.limb, target);
    features.push_back({PointKind::saddle, solver.distances(j.vertex), junction_tol * j.limb_length, !exempt});
  }
  Table3 t;
  for (const auto& f : features) {
    t.total += f.required;
    if (f.kind == PointKind::maximum) t.tips += 1;
    else t.junctions += f.required;
  }
  for (const auto& p : d.points) {
    Feature* near = nullptr;
    for (auto& f : features) {
      if (f.kind == p.kind && f.dist[p.vertex] <= f.tolerance && (!near || !near->found)) near = &f;
    }
    if (!near) {
      ++t.incorrect;
    } else if (near->found || !near->required) {
      ++t.redundant;
    } else {
      near->found = true;
      ++t.captured;
      if (near->kind == PointKind::maximum) ++t.tips_found;
      else ++t.junctions_found;
    }
  }
  for (const auto& f : features) t.missing += f.required && !f.found;
  return t;
}

}  // namespace topomatch::testing
