// Minimum-cost assignment of a rectangular cost matrix (Kuhn's Hungarian method, 1955, in the
// O(n²·m) shortest-augmenting-path form with row and column potentials). Written here because no
// Debian library offers it for real-valued costs: OpenCV has no public solver and dlib's
// max_cost_assignment accepts integer costs only.
#pragma once

#include <cstddef>
#include <vector>

namespace saccade::track {

class Assignment {
 public:
  // Assigns each row of the rows x cols matrix `cost` (row-major, finite values) to a distinct
  // column, or each column to a distinct row when rows > cols, minimizing the total cost.
  // Returns, per row, its column or -1 (rows left over when rows > cols). Buffers are reused
  // across calls.
  const std::vector<int>& solve(const std::vector<double>& cost, size_t rows, size_t cols);

 private:
  void solve_wide(const double* cost, size_t rows, size_t cols, bool transposed);
  std::vector<double> transposed_, u_, v_, min_to_;
  std::vector<int> column_row_, way_, result_;
  std::vector<char> used_;
};

}  // namespace saccade::track
