// Ranking by the collection: diffusion over a nearest-neighbour graph of the
// stored models (docs/method.md, "Ranking by the collection").
//
// Each stored model is a node with two neighbour lists: its nearest models by
// the spectral method's ranked distance (its own shape gate applied) and by
// the shape term alone. The affinity of an edge i -> j is
// exp(-d^2 / (s_i s_j)), s the distance to the node's scale_rank-th
// neighbour (local scaling); the shape list counts with weight
// shape_weight * u_i * u_mean, u_i the node's gate openness and u_mean the
// mean over the collection: the extrinsic view joins where the node's
// spectral neighbourhood is flat, and the more so the more of the collection
// is like that (a web collection rather than a pose collection). No per-set
// weight: both factors are measured. Every node also keeps a self loop of
// weight 1 plus the shape list's weight.
// Rows are normalised into the transition matrix P.
//
// A query (stored or uploaded: it need not be a node) is seeded by the same
// two lists of its own, y. Its score for node x is the tensor-product
// diffusion of Donoser & Bischof (2013) restricted to the query's row:
// s_x = sum_{t=1..T} <y P^(t-1), e_x P^t>, the overlap of the walks of t steps
// from the query and from x. It is computed as s = P r with
// r = sum_t P^(t-1) (y P^(t-1))^T, so that s_x splits exactly over x's
// out-neighbours m as P_xm r_m: the m that carry most of it are the `via`
// models a result is explained by. Every propagated vector keeps at most
// `reach` entries (the largest), so a query's cost is bounded whatever the
// collection's size. Plain C++: no geometry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

struct DiffusionOptions {
  std::size_t neighbours = 7;   ///< k of each neighbour list
  std::size_t scale_rank = 4;   ///< s = the distance to this neighbour (at most `neighbours`)
  std::size_t steps = 5;        ///< T
  double self_weight = 1.0;     ///< the self loop's affinity
  double shape_weight = 2.0;    ///< the shape list's weight per unit of u_i * u_mean
  std::size_t reach = 512;     ///< entries kept in each propagated vector
};

/// One neighbour of a node or query: a node (its slot) and its distance.
struct GraphEdge {
  std::uint32_t node = 0;
  float distance = 0.0f;
};

/// What a node (or a query) brings to the graph: its nearest nodes by each
/// view, ascending distance, at most `neighbours` each, and its shape gate's
/// openness u in [0, 1].
struct Neighbourhood {
  std::vector<GraphEdge> spectral;
  std::vector<GraphEdge> shape;
  double openness = 0.0;
};

/// The scale s of a list: the distance to its scale_rank-th entry (its last
/// where it is shorter), never below a small positive floor.
double neighbourhood_scale(std::span<const GraphEdge> list, const DiffusionOptions& options);

/// A node's transition row: (node, probability), its self loop included.
struct Transition {
  std::uint32_t node = 0;
  double p = 0.0;
};

/// The graph of a collection, by slot. Slots are dense positions the caller
/// maps to its models; a free slot has no edges and no node points to it.
class DiffusionGraph {
public:
  explicit DiffusionGraph(DiffusionOptions options = {}) : options_(options) {}

  const DiffusionOptions& options() const noexcept { return options_; }
  std::size_t slots() const noexcept { return nodes_.size(); }
  /// Sets (or replaces) the neighbourhood of `slot`, growing the graph as
  /// needed; the lists are cut to options().neighbours. Rows of the slot and
  /// of nodes pointing to it are recomputed.
  void set(std::uint32_t slot, Neighbourhood n);
  /// Frees `slot`: its edges go, and the nodes that pointed to it lose that
  /// edge (the caller gives them a new neighbourhood when it can).
  void clear(std::uint32_t slot);
  bool used(std::uint32_t slot) const noexcept { return slot < nodes_.size() && nodes_[slot].used; }
  const Neighbourhood& neighbourhood(std::uint32_t slot) const { return nodes_[slot].n; }
  /// The nodes whose lists name `slot`.
  const std::vector<std::uint32_t>& pointing_to(std::uint32_t slot) const { return nodes_[slot].in; }
  std::span<const Transition> row(std::uint32_t slot) const { return nodes_[slot].row; }
  std::size_t memory_bytes() const noexcept;
  /// The mean gate openness u_mean the rows were last built with.
  double mean_openness() const noexcept { return row_mean_; }
  /// Between begin_batch() and end_batch() set() and clear() leave the rows
  /// alone; end_batch() builds every row once (a build of n nodes then costs
  /// O(n) rows, not a row per change of the mean).
  void begin_batch() noexcept { batch_ = true; }
  void end_batch();

private:
  struct Node {
    bool used = false;
    Neighbourhood n;
    double spectral_scale = 1.0, shape_scale = 1.0;
    std::vector<Transition> row;       ///< out-edges, normalised, self loop included
    std::vector<std::uint32_t> in;     ///< nodes with an out-edge to this one (self excluded)
  };
  void rebuild_row(std::uint32_t slot);
  void link(std::uint32_t from, const Neighbourhood& n, bool add);
  /// Every row again when the mean has moved by more than a hundredth since
  /// they were built.
  void follow_mean();
  /// The mean openness of the used nodes now (row_mean_ is the one the rows were built with).
  double current_mean() const noexcept;
  DiffusionOptions options_;
  std::vector<Node> nodes_;
  double openness_sum_ = 0.0;
  std::size_t used_ = 0;
  double row_mean_ = 0.0;
  bool batch_ = false;
};

/// One node's diffused score for a query, and the out-neighbours of the node
/// that carried most of it (`via`: at most three, by descending share, the
/// node itself left out; each carried at least a tenth of the score).
struct DiffusedScore {
  std::uint32_t node = 0;
  double score = 0.0;
  std::vector<std::uint32_t> via;
};

/// The weights a query's seeds start the walk with (normalised to sum 1):
/// each list's entries by affinity exp(-d^2 / (s_q s_j)), the shape list's
/// times shape_weight * u_q * u_mean. Entries that are not used nodes are ignored.
std::vector<Transition> diffusion_seeds(const DiffusionGraph& graph, const Neighbourhood& query);

/// The `k` best-scored nodes (0: every node reached), best first, ties by
/// ascending slot. `exclude` (a stored query's own slot, or any slot past
/// the graph) is never returned but may carry the walk.
std::vector<DiffusedScore> diffuse(const DiffusionGraph& graph, const Neighbourhood& query, std::size_t k,
                                   std::uint32_t exclude = UINT32_MAX);

}  // namespace topomatch
