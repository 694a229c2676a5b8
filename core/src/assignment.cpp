// Paper section 4.2: the MWMCB matching of two topological point sets, solved
// as a rectangular assignment problem by the Hungarian method in its
// shortest-augmenting-path form (Kuhn-Munkres with potentials, as in
// Jonker-Volgenant). All weights are negated into costs; rows are added one at
// a time, each by a Dijkstra-like search over reduced costs.
#include "topomatch/assignment.hpp"

#include <cassert>
#include <limits>

namespace topomatch {

void AssignmentWorkspace::reserve(std::size_t rows, std::size_t cols) {
  const std::size_t n = rows < cols ? rows : cols;
  const std::size_t m = rows < cols ? cols : rows;
  if (transposed_.size() < rows * cols) transposed_.resize(rows * cols);
  if (u_.size() < n + 1) u_.resize(n + 1);
  if (v_.size() < m + 1) {
    v_.resize(m + 1);
    min_slack_.resize(m + 1);
    row_of_column_.resize(m + 1);
    way_.resize(m + 1);
    used_.resize(m + 1);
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

  // 1-based arrays; column 0 is the virtual start of each augmenting path.
  double* u = ws.u_.data();
  double* v = ws.v_.data();
  double* min_slack = ws.min_slack_.data();
  std::int32_t* row_of = ws.row_of_column_.data();
  std::int32_t* way = ws.way_.data();
  char* used = ws.used_.data();
  for (std::size_t i = 0; i <= n; ++i) u[i] = 0.0;
  for (std::size_t j = 0; j <= m; ++j) {
    v[j] = 0.0;
    row_of[j] = 0;
    way[j] = 0;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();

  for (std::size_t i = 1; i <= n; ++i) {
    row_of[0] = static_cast<std::int32_t>(i);
    std::size_t j0 = 0;
    for (std::size_t j = 0; j <= m; ++j) {
      min_slack[j] = inf;
      used[j] = 0;
    }
    do {
      used[j0] = 1;
      const std::size_t i0 = static_cast<std::size_t>(row_of[j0]);
      const double* cost_row = w + (i0 - 1) * m;
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = -cost_row[j - 1] - u[i0] - v[j];
        if (reduced < min_slack[j]) {
          min_slack[j] = reduced;
          way[j] = static_cast<std::int32_t>(j0);
        }
        if (min_slack[j] < delta) {
          delta = min_slack[j];
          j1 = j;
        }
      }
      assert(j1 != 0);
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_slack[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const std::size_t j1 = static_cast<std::size_t>(way[j0]);
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }

  // The total is summed from the weights themselves, not from the potentials,
  // so that it carries no accumulated rounding of the dual updates.
  double total = 0.0;
  for (std::size_t j = 1; j <= m; ++j) {
    if (row_of[j] == 0) continue;
    const std::size_t r = static_cast<std::size_t>(row_of[j]) - 1;  // row of the solved (n x m) problem
    const std::size_t c = j - 1;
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
