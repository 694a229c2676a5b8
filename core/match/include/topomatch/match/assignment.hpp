// Rectangular assignment (paper section 4.2): the maximum-weight
// maximum-cardinality bipartite matching that Sim_pointset is built on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace topomatch {

/// Scratch memory of max_weight_assignment, kept by callers that solve many
/// small problems in a row (ranking) so that no call allocates once it has
/// grown to the largest size seen. Not shared between threads.
class AssignmentWorkspace {
public:
  /// Grows the buffers for problems up to `rows` x `cols` (either orientation).
  void reserve(std::size_t rows, std::size_t cols);

private:
  friend double max_weight_assignment(std::span<const double>, std::size_t, std::size_t,
                                      std::span<std::int32_t>, AssignmentWorkspace&);
  std::vector<double> transposed_, u_, v_, path_cost_;
  std::vector<std::int32_t> column_of_row_, row_of_column_, path_, remaining_;
  std::vector<char> row_in_tree_, column_in_tree_;
};

/// Maximum-weight assignment of min(rows, cols) disjoint (row, column) pairs:
/// every row is matched when rows <= cols, every column otherwise, and among
/// those matchings the total weight is the largest. Exact (shortest augmenting
/// paths with potentials, O(min^2 * max)); ties are broken deterministically.
///
/// `weights` is row-major, rows * cols finite numbers (any sign).
/// `row_to_column` must hold `rows` entries and receives the matched column of
/// each row, or -1 for rows left unmatched when rows > cols.
/// Returns the total weight of the matching (0 when rows or cols is 0).
double max_weight_assignment(std::span<const double> weights, std::size_t rows, std::size_t cols,
                             std::span<std::int32_t> row_to_column, AssignmentWorkspace& workspace);

/// The same with its own workspace: one call, one allocation.
struct Assignment {
  std::vector<std::int32_t> row_to_column;  ///< per row, the matched column or -1
  double total = 0.0;                       ///< sum of the matched weights
};
Assignment max_weight_assignment(std::span<const double> weights, std::size_t rows, std::size_t cols);

}  // namespace topomatch
