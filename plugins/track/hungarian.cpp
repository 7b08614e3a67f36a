#include "hungarian.hpp"

#include <algorithm>
#include <limits>

namespace saccade::track {

const std::vector<int>& Assignment::solve(const std::vector<double>& cost, size_t rows,
                                          size_t cols) {
  result_.assign(rows, -1);
  if (rows == 0 || cols == 0) return result_;
  if (rows <= cols) {
    solve_wide(cost.data(), rows, cols, false);
  } else {
    transposed_.resize(rows * cols);
    for (size_t r = 0; r < rows; ++r)
      for (size_t c = 0; c < cols; ++c) transposed_[c * rows + r] = cost[r * cols + c];
    solve_wide(transposed_.data(), cols, rows, true);
  }
  return result_;
}

// n <= m rows of m columns. Rows are added one at a time; each addition finds the shortest
// augmenting path in the reduced costs cost - u[row] - v[col] (Dijkstra over columns, index 0
// being a virtual column), then updates the potentials so that reduced costs stay >= 0 and are 0
// along the matching.
void Assignment::solve_wide(const double* cost, size_t n, size_t m, bool transposed) {
  const double inf = std::numeric_limits<double>::infinity();
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  column_row_.assign(m + 1, 0);  // 1-based row matched to each column, 0 = none
  way_.assign(m + 1, 0);
  min_to_.resize(m + 1);
  used_.resize(m + 1);
  for (size_t row = 1; row <= n; ++row) {
    column_row_[0] = static_cast<int>(row);
    size_t col0 = 0;
    std::fill(min_to_.begin(), min_to_.end(), inf);
    std::fill(used_.begin(), used_.end(), 0);
    do {
      used_[col0] = 1;
      const size_t r0 = static_cast<size_t>(column_row_[col0]);
      double delta = inf;
      size_t next = 0;
      for (size_t col = 1; col <= m; ++col) {
        if (used_[col]) continue;
        const double reduced = cost[(r0 - 1) * m + (col - 1)] - u_[r0] - v_[col];
        if (reduced < min_to_[col]) {
          min_to_[col] = reduced;
          way_[col] = static_cast<int>(col0);
        }
        if (min_to_[col] < delta) {
          delta = min_to_[col];
          next = col;
        }
      }
      for (size_t col = 0; col <= m; ++col) {
        if (used_[col]) {
          u_[static_cast<size_t>(column_row_[col])] += delta;
          v_[col] -= delta;
        } else {
          min_to_[col] -= delta;
        }
      }
      col0 = next;
    } while (column_row_[col0] != 0);
    // Flip the augmenting path.
    do {
      const size_t prev = static_cast<size_t>(way_[col0]);
      column_row_[col0] = column_row_[prev];
      col0 = prev;
    } while (col0 != 0);
  }
  for (size_t col = 1; col <= m; ++col) {
    if (column_row_[col] == 0) continue;
    const size_t row = static_cast<size_t>(column_row_[col]) - 1;
    if (transposed)
      result_[col - 1] = static_cast<int>(row);
    else
      result_[row] = static_cast<int>(col - 1);
  }
}

}  // namespace saccade::track
