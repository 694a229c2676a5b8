// Paper section 4.2: the MWMCB matching of two topological point sets, solved
// as a rectangular assignment problem by shortest augmenting paths (the
// Hungarian method in the form of Jonker and Volgenant 1987, with the
// rectangular treatment of Crouse 2016). Weights are negated into costs. Rows
// are added one at a time; each addition is a Dijkstra search over reduced
// costs c(i, j) - u(i) - v(j) >= 0 that stops at the first free column, then
// the potentials are updated so that every matched edge stays tight.
// Unmatched columns keep v = 0, which is what makes the result optimal when
// there are more columns than rows.
#include "topomatch/match/assignment.hpp"

#include <cassert>
#include <limits>

namespace topomatch {

void AssignmentWorkspace::reserve(std::size_t rows, std::size_t cols) {
  const std::size_t n = rows < cols ? rows : cols;
  const std::size_t m = rows < cols ? cols : rows;
  if (transposed_.size() < rows * cols) transposed_.resize(rows * cols);
  if (u_.size() < n) {
    u_.resize(n);
    column_of_row_.resize(n);
    row_in_tree_.resize(n);
  }
  if (v_.size() < m) {
    v_.resize(m);
    path_cost_.resize(m);
    row_of_column_.resize(m);
    path_.resize(m);
    remaining_.resize(m);
    column_in_tree_.resize(m);
  }
}

double max_weight_assignment(std::span<const double> weights, std::size_t rows, std::size_t cols,
                             std::span<std::int32_t> row_to_column, AssignmentWorkspace& ws) {
  assert(weights.size() == rows * cols);
  assert(row_to_column.size() == rows);
  for (auto& c : row_to_column) c = -1;
  if (rows == 0 || cols == 0) return 0.0;

  // The solver wants n <= m; a tall matrix is solved transposed.
  const bool transpose = rows > cols;
  const std::size_t n = transpose ? cols : rows;
  const std::size_t m = transpose ? rows : cols;
  ws.reserve(rows, cols);
  const double* w = weights.data();
  if (transpose) {
    for (std::size_t i = 0; i < rows; ++i)
      for (std::size_t j = 0; j < cols; ++j) ws.transposed_[j * rows + i] = w[i * cols + j];
    w = ws.transposed_.data();
  }
  // cost(i, j) = -w(i, j).
  double* u = ws.u_.data();
  double* v = ws.v_.data();
  double* path_cost = ws.path_cost_.data();
  std::int32_t* column_of = ws.column_of_row_.data();
  std::int32_t* row_of = ws.row_of_column_.data();
  std::int32_t* path = ws.path_.data();
  std::int32_t* remaining = ws.remaining_.data();
  char* row_in_tree = ws.row_in_tree_.data();
  char* column_in_tree = ws.column_in_tree_.data();
  constexpr double inf = std::numeric_limits<double>::infinity();

  for (std::size_t j = 0; j < m; ++j) {
    v[j] = 0.0;
    row_of[j] = -1;
  }
  // Row reduction and a greedy start: u(i) = the row's least cost keeps the
  // duals feasible with v = 0, and each row whose least-cost column is still
  // free takes it as a tight edge. Only the other rows need a search.
  for (std::size_t i = 0; i < n; ++i) {
    const double* wi = w + i * m;
    std::size_t best = 0;
    for (std::size_t j = 1; j < m; ++j)
      if (wi[j] > wi[best]) best = j;
    u[i] = -wi[best];
    column_of[i] = -1;
    if (row_of[best] < 0) {
      row_of[best] = static_cast<std::int32_t>(i);
      column_of[i] = static_cast<std::int32_t>(best);
    }
  }

  for (std::size_t start = 0; start < n; ++start) {
    if (column_of[start] >= 0) continue;
    for (std::size_t i = 0; i < n; ++i) row_in_tree[i] = 0;
    std::size_t left = m;
    for (std::size_t j = 0; j < m; ++j) {
      path_cost[j] = inf;
      column_in_tree[j] = 0;
      remaining[j] = static_cast<std::int32_t>(m - 1 - j);
    }
    double reached = 0.0;  // cost of the shortest path to the last column taken
    std::size_t i = start;
    std::int32_t sink = -1;
    while (sink < 0) {
      row_in_tree[i] = 1;
      const double* wi = w + i * m;
      const double base = reached - u[i];
      std::size_t pick = 0;
      double lowest = inf;
      for (std::size_t k = 0; k < left; ++k) {
        const std::size_t j = static_cast<std::size_t>(remaining[k]);
        const double r = base - wi[j] - v[j];
        if (r < path_cost[j]) {
          path[j] = static_cast<std::int32_t>(i);
          path_cost[j] = r;
        }
        // Among equal costs a free column ends the search sooner.
        if (path_cost[j] < lowest || (path_cost[j] == lowest && row_of[j] < 0)) {
          lowest = path_cost[j];
          pick = k;
        }
      }
      assert(lowest < inf);
      reached = lowest;
      const std::size_t j = static_cast<std::size_t>(remaining[pick]);
      column_in_tree[j] = 1;
      remaining[pick] = remaining[--left];
      if (row_of[j] < 0)
        sink = static_cast<std::int32_t>(j);
      else
        i = static_cast<std::size_t>(row_of[j]);
    }

    u[start] += reached;
    for (std::size_t r = 0; r < n; ++r)
      if (row_in_tree[r] && r != start) u[r] += reached - path_cost[static_cast<std::size_t>(column_of[r])];
    for (std::size_t j = 0; j < m; ++j)
      if (column_in_tree[j]) v[j] -= reached - path_cost[j];

    // Flip the alternating path back to `start`.
    for (std::size_t j = static_cast<std::size_t>(sink);;) {
      const std::size_t r = static_cast<std::size_t>(path[j]);
      row_of[j] = static_cast<std::int32_t>(r);
      const std::int32_t previous = column_of[r];
      column_of[r] = static_cast<std::int32_t>(j);
      if (r == start) break;
      j = static_cast<std::size_t>(previous);
    }
  }

  // The total is summed from the weights themselves, not from the potentials,
  // so that it carries no rounding of the dual updates.
  double total = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t c = static_cast<std::size_t>(column_of[r]);
    total += w[r * m + c];
    if (transpose)
      row_to_column[c] = static_cast<std::int32_t>(r);
    else
      row_to_column[r] = static_cast<std::int32_t>(c);
  }
  return total;
}

Assignment max_weight_assignment(std::span<const double> weights, std::size_t rows, std::size_t cols) {
  AssignmentWorkspace workspace;
  Assignment result;
  result.row_to_column.resize(rows);
  result.total = max_weight_assignment(weights, rows, cols, result.row_to_column, workspace);
  return result;
}

}  // namespace topomatch
