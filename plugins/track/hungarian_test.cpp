// Tests of the Hungarian assignment (hungarian.hpp) against scipy.optimize.linear_sum_assignment
// on seeded random matrices, square and rectangular both ways, and on hand-solved cases.
#include "hungarian.hpp"

#include <saccade/test/harness.hpp>

#include <random>
#include <sstream>

using namespace saccade::test;
using saccade::track::Assignment;

namespace {

double total(const std::vector<double>& cost, size_t cols, const std::vector<int>& match) {
  double sum = 0;
  for (size_t r = 0; r < match.size(); ++r)
    if (match[r] >= 0) sum += cost[r * cols + size_t(match[r])];
  return sum;
}

}  // namespace

TEST_CASE("hungarian: hand-solved cases") {
  Assignment a;
  // Greedy (row 0 takes its cheapest column 0) costs 1 + 100; optimal is 2 + 3.
  CHECK(a.solve({1, 2, 3, 100}, 2, 2) == std::vector<int>{1, 0});
  // Three rows, two columns: leaving row 0 out costs 2 + 4 = 6; row 1 out 13, row 2 out 7.
  CHECK(a.solve({5, 9, 1, 2, 4, 8}, 3, 2) == std::vector<int>{-1, 1, 0});
  // One row, three columns.
  CHECK(a.solve({3, 1, 2}, 1, 3) == std::vector<int>{1});
  CHECK(a.solve({}, 0, 4).empty());
  CHECK(a.solve({}, 3, 0) == std::vector<int>{-1, -1, -1});
}

TEST_CASE("hungarian: equals scipy's linear_sum_assignment on random matrices") {
  const fs::path dir = scratch_dir("hungarian_scipy");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  std::bernoulli_distribution forbidden(0.15);
  struct Case {
    size_t rows, cols;
    std::vector<double> cost;
  };
  std::vector<Case> cases;
  for (auto [rows, cols] : {std::pair<size_t, size_t>{1, 1}, {2, 2}, {5, 5}, {8, 8}, {3, 7},
                            {7, 3}, {12, 12}, {10, 4}, {4, 10}, {20, 20}})
    for (int rep = 0; rep < 3; ++rep) {
      Case c{rows, cols, std::vector<double>(rows * cols)};
      // Some large "forbidden" entries, as the tracker uses.
      for (double& v : c.cost) v = forbidden(rng) ? 1e9 : uniform(rng);
      cases.push_back(std::move(c));
    }
  std::ostringstream script;
  script.precision(17);
  script << "import numpy as np\nfrom scipy.optimize import linear_sum_assignment\n";
  script << "cases = [\n";
  for (const Case& c : cases) {
    script << "  (" << c.rows << ", " << c.cols << ", [";
    for (double v : c.cost) script << v << ",";
    script << "]),\n";
  }
  script << "]\nfor rows, cols, cost in cases:\n"
            "    m = np.array(cost).reshape(rows, cols)\n"
            "    r, c = linear_sum_assignment(m)\n"
            "    out = [-1] * rows\n"
            "    for i, j in zip(r, c): out[i] = int(j)\n"
            "    print(repr(float(m[r, c].sum())), ' '.join(map(str, out)))\n";
  std::istringstream lines(run_python(dir, script.str()));
  Assignment a;
  for (const Case& c : cases) {
    CAPTURE(c.rows);
    CAPTURE(c.cols);
    double scipy_total = 0;
    REQUIRE(static_cast<bool>(lines >> scipy_total));
    std::vector<int> scipy_match(c.rows);
    for (int& j : scipy_match) REQUIRE(static_cast<bool>(lines >> j));
    const std::vector<int>& match = a.solve(c.cost, c.rows, c.cols);
    CHECK(total(c.cost, c.cols, match) == doctest::Approx(scipy_total).epsilon(1e-12));
    // Continuous random costs have a unique optimum: the same assignment.
    CHECK(match == scipy_match);
  }
}
