#include "topomatch/match/diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace topomatch {

namespace {

/// Distances at or below this are treated as this when scaling, so that a
/// node whose neighbours are copies of it still has a finite affinity.
constexpr double min_scale = 1e-6;

double affinity(double d, double s_from, double s_to) { return std::exp(-d * d / (s_from * s_to)); }

using SparseVector = std::vector<Transition>;  // (node, value), no order

/// Keeps the `reach` largest entries.
void truncate(SparseVector& v, std::size_t reach) {
  if (v.size() <= reach) return;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(reach), v.end(),
                   [](const Transition& a, const Transition& b) { return a.p > b.p; });
  v.resize(reach);
}

/// A sum of sparse contributions over the graph's slots: a dense array
/// reused from call to call (one per thread) and the list of slots touched,
/// so that each product costs what it touches, not the graph's size.
class Accumulator {
public:
  void reset(std::size_t slots) {
    if (value_.size() < slots) value_.resize(slots, 0.0);
  }
  void add(std::uint32_t node, double v) {
    if (value_[node] == 0.0) touched_.push_back(node);
    value_[node] += v;
  }
  /// The sum as a sparse vector (kept to `reach` entries); the array is
  /// left zeroed for the next use.
  SparseVector take(std::size_t reach) {
    SparseVector out;
    out.reserve(touched_.size());
    for (const std::uint32_t node : touched_) {
      if (value_[node] != 0.0) out.push_back({node, value_[node]});
      value_[node] = 0.0;
    }
    touched_.clear();
    truncate(out, reach);
    return out;
  }

private:
  std::vector<double> value_;
  std::vector<std::uint32_t> touched_;
};

Accumulator& accumulator(const DiffusionGraph& g) {
  thread_local Accumulator acc;
  acc.reset(g.slots());
  return acc;
}

/// v P: where the walk goes from v in one step.
SparseVector forward(const DiffusionGraph& g, const SparseVector& v) {
  Accumulator& acc = accumulator(g);
  for (const Transition& e : v)
    for (const Transition& t : g.row(e.node)) acc.add(t.node, e.p * t.p);
  return acc.take(g.options().reach);
}

/// P_xj: the probability of the step x -> j (0 when there is no edge).
double step(const DiffusionGraph& g, std::uint32_t x, std::uint32_t j) {
  for (const Transition& t : g.row(x))
    if (t.node == j) return t.p;
  return 0.0;
}

/// P u: each node's expectation of u one step ahead.
SparseVector backward(const DiffusionGraph& g, const SparseVector& u) {
  Accumulator& acc = accumulator(g);
  for (const Transition& e : u) {
    if (const double p = step(g, e.node, e.node); p > 0.0) acc.add(e.node, p * e.p);
    for (const std::uint32_t x : g.pointing_to(e.node))
      if (const double p = step(g, x, e.node); p > 0.0) acc.add(x, p * e.p);
  }
  return acc.take(g.options().reach);
}

}  // namespace

double neighbourhood_scale(std::span<const GraphEdge> list, const DiffusionOptions& options) {
  if (list.empty()) return 1.0;
  const std::size_t at = std::min(std::max<std::size_t>(options.scale_rank, 1), list.size()) - 1;
  return std::max(min_scale, static_cast<double>(list[at].distance));
}

void DiffusionGraph::link(std::uint32_t from, const Neighbourhood& n, bool add) {
  std::vector<std::uint32_t> targets;
  for (const auto* list : {&n.spectral, &n.shape})
    for (const GraphEdge& e : *list)
      if (e.node != from) targets.push_back(e.node);
  std::sort(targets.begin(), targets.end());
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  // A target not set yet gets its slot now, so that it knows who points to it.
  if (add && !targets.empty() && targets.back() >= nodes_.size()) nodes_.resize(static_cast<std::size_t>(targets.back()) + 1);
  for (const std::uint32_t t : targets) {
    if (t >= nodes_.size()) continue;
    auto& in = nodes_[t].in;
    if (add) {
      in.insert(std::lower_bound(in.begin(), in.end(), from), from);
    } else if (const auto it = std::lower_bound(in.begin(), in.end(), from); it != in.end() && *it == from) {
      in.erase(it);
    }
  }
}

void DiffusionGraph::rebuild_row(std::uint32_t slot) {
  Node& node = nodes_[slot];
  node.row.clear();
  if (!node.used) return;
  std::unordered_map<std::uint32_t, double> w;
  const double shape_w = options_.shape_weight * node.n.openness * row_mean_;
  // The self loop grows with the shape list, so that a node's own share of
  // its row stays that of its spectral neighbours.
  w[slot] += options_.self_weight * (1.0 + shape_w);
  for (const GraphEdge& e : node.n.spectral)
    if (used(e.node) && e.node != slot)
      w[e.node] += affinity(e.distance, node.spectral_scale, nodes_[e.node].spectral_scale);
  if (shape_w > 0.0)
    for (const GraphEdge& e : node.n.shape)
      if (used(e.node) && e.node != slot)
        w[e.node] += shape_w * affinity(e.distance, node.shape_scale, nodes_[e.node].shape_scale);
  double total = 0.0;
  for (const auto& [j, a] : w) total += a;
  for (const auto& [j, a] : w) node.row.push_back({j, a / total});
  std::sort(node.row.begin(), node.row.end(), [](const Transition& a, const Transition& b) { return a.node < b.node; });
}

void DiffusionGraph::set(std::uint32_t slot, Neighbourhood n) {
  if (slot >= nodes_.size()) nodes_.resize(static_cast<std::size_t>(slot) + 1);
  Node& node = nodes_[slot];
  if (node.used) {
    link(slot, node.n, false);
    openness_sum_ -= node.n.openness;
    --used_;
  }
  if (n.spectral.size() > options_.neighbours) n.spectral.resize(options_.neighbours);
  if (n.shape.size() > options_.neighbours) n.shape.resize(options_.neighbours);
  const double spectral_scale = neighbourhood_scale(n.spectral, options_);
  const double shape_scale = neighbourhood_scale(n.shape, options_);
  const bool rescaled = !node.used || spectral_scale != node.spectral_scale || shape_scale != node.shape_scale;
  node.used = true;
  node.n = std::move(n);
  node.spectral_scale = spectral_scale;
  node.shape_scale = shape_scale;
  openness_sum_ += node.n.openness;
  ++used_;
  link(slot, node.n, true);  // may grow nodes_: `node` is not used after it
  if (batch_) return;
  rebuild_row(slot);
  // The affinities of edges into this node use its scale.
  if (rescaled)
    for (const std::uint32_t x : std::vector<std::uint32_t>(nodes_[slot].in)) rebuild_row(x);
  follow_mean();
}

void DiffusionGraph::clear(std::uint32_t slot) {
  if (!used(slot)) return;
  Node& node = nodes_[slot];
  link(slot, node.n, false);
  openness_sum_ -= node.n.openness;
  --used_;
  node.used = false;
  node.n = {};
  node.row.clear();
  if (batch_) return;
  for (const std::uint32_t x : std::vector<std::uint32_t>(node.in)) rebuild_row(x);
  follow_mean();
}

double DiffusionGraph::current_mean() const noexcept {
  return used_ ? std::max(0.0, openness_sum_) / static_cast<double>(used_) : 0.0;
}

void DiffusionGraph::follow_mean() {
  const double mean = current_mean();
  if (std::fabs(mean - row_mean_) <= 0.01) return;
  row_mean_ = mean;
  for (std::uint32_t s = 0; s < nodes_.size(); ++s) rebuild_row(s);
}

void DiffusionGraph::end_batch() {
  batch_ = false;
  row_mean_ = current_mean();
  for (std::uint32_t s = 0; s < nodes_.size(); ++s) rebuild_row(s);
}

std::size_t DiffusionGraph::memory_bytes() const noexcept {
  std::size_t bytes = nodes_.capacity() * sizeof(Node);
  for (const Node& n : nodes_)
    bytes += (n.n.spectral.capacity() + n.n.shape.capacity()) * sizeof(GraphEdge) +
             n.row.capacity() * sizeof(Transition) + n.in.capacity() * sizeof(std::uint32_t);
  return bytes;
}

std::vector<Transition> diffusion_seeds(const DiffusionGraph& graph, const Neighbourhood& query) {
  const DiffusionOptions& o = graph.options();
  std::unordered_map<std::uint32_t, double> w;
  auto add = [&](const std::vector<GraphEdge>& list, double weight, bool shape) {
    if (weight <= 0.0) return;
    const std::size_t n = std::min(list.size(), o.neighbours);
    const double s = neighbourhood_scale(std::span(list.data(), n), o);
    for (std::size_t i = 0; i < n; ++i) {
      const GraphEdge& e = list[i];
      if (!graph.used(e.node)) continue;
      const Neighbourhood& target = graph.neighbourhood(e.node);
      const double s_to = neighbourhood_scale(shape ? target.shape : target.spectral, o);
      w[e.node] += weight * affinity(e.distance, s, s_to);
    }
  };
  add(query.spectral, 1.0, false);
  add(query.shape, o.shape_weight * query.openness * graph.mean_openness(), true);
  double total = 0.0;
  for (const auto& [node, a] : w) total += a;
  std::vector<Transition> seeds;
  if (!(total > 0.0)) return seeds;
  for (const auto& [node, a] : w) seeds.push_back({node, a / total});
  std::sort(seeds.begin(), seeds.end(), [](const Transition& a, const Transition& b) { return a.node < b.node; });
  return seeds;
}

std::vector<DiffusedScore> diffuse(const DiffusionGraph& graph, const Neighbourhood& query, std::size_t k,
                                   std::uint32_t exclude) {
  const DiffusionOptions& o = graph.options();
  SparseVector v = diffusion_seeds(graph, query);
  if (v.empty()) return {};
  // r = sum_t P^(t-1) v_t, v_t = y P^(t-1).
  std::vector<SparseVector> terms;
  for (std::size_t t = 1; t <= std::max<std::size_t>(o.steps, 1); ++t) {
    SparseVector u = v;
    for (std::size_t s = 1; s < t; ++s) u = backward(graph, u);
    terms.push_back(std::move(u));
    if (t < o.steps) v = forward(graph, v);
  }
  Accumulator& sum = accumulator(graph);
  for (const SparseVector& u : terms)
    for (const Transition& e : u) sum.add(e.node, e.p);
  const SparseVector rv = sum.take(o.reach);
  std::unordered_map<std::uint32_t, double> r_kept;
  r_kept.reserve(rv.size());
  for (const Transition& e : rv) r_kept[e.node] = e.p;
  const SparseVector s = backward(graph, rv);

  std::vector<DiffusedScore> out;
  out.reserve(s.size());
  for (const Transition& e : s)
    if (e.node != exclude && e.p > 0.0) out.push_back({e.node, e.p, {}});
  auto better = [](const DiffusedScore& a, const DiffusedScore& b) {
    return a.score != b.score ? a.score > b.score : a.node < b.node;
  };
  if (k > 0 && out.size() > k) {
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k), out.end(), better);
    out.resize(k);
  } else {
    std::sort(out.begin(), out.end(), better);
  }
  // s_x = sum_m P_xm r_m: the out-neighbours with the largest shares.
  for (DiffusedScore& d : out) {
    std::vector<Transition> shares;
    for (const Transition& t : graph.row(d.node)) {
      if (t.node == d.node || t.node == exclude) continue;
      const auto it = r_kept.find(t.node);
      if (it != r_kept.end() && t.p * it->second >= 0.1 * d.score) shares.push_back({t.node, t.p * it->second});
    }
    std::sort(shares.begin(), shares.end(), [](const Transition& a, const Transition& b) {
      return a.p != b.p ? a.p > b.p : a.node < b.node;
    });
    for (std::size_t i = 0; i < std::min<std::size_t>(3, shares.size()); ++i) d.via.push_back(shares[i].node);
  }
  return out;
}

}  // namespace topomatch
