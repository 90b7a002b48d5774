// The gated Hungarian against brute force over every partial one-to-one map.
#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robust/assignment.hpp"

namespace mocaplabel::robust {
namespace {

// Minimal total over all partial injective maps rows -> cols, a row left out costing `unassigned`.
double brute_force(const Eigen::MatrixXd& c, double unassigned, int row, std::vector<char>& used) {
  if (row == c.rows()) return 0.0;
  double best = unassigned + brute_force(c, unassigned, row + 1, used);
  for (Eigen::Index j = 0; j < c.cols(); ++j) {
    if (used[static_cast<size_t>(j)] || c(row, j) >= unassigned) continue;
    used[static_cast<size_t>(j)] = 1;
    best = std::min(best, c(row, j) + brute_force(c, unassigned, row + 1, used));
    used[static_cast<size_t>(j)] = 0;
  }
  return best;
}

TEST(RobustAssignment, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> size(0, 6);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = size(rng), cols = size(rng);
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) c(i, j) = u(rng);
    const double unassigned = 0.2 + 0.8 * u(rng);  // some entries are gated out
    double total = -1.0;
    const auto a = solve_assignment(c, unassigned, &total);
    ASSERT_EQ(a.size(), static_cast<size_t>(rows));
    std::vector<char> used(static_cast<size_t>(cols), 0);
    const double expected = brute_force(c, unassigned, 0, used);
    EXPECT_NEAR(total, expected, 1e-9) << "trial " << trial;
    // The returned map is one-to-one, respects the gate and adds up to `total`.
    std::vector<int> seen;
    double sum = 0.0;
    for (int i = 0; i < rows; ++i) {
      if (a[static_cast<size_t>(i)] < 0) {
        sum += unassigned;
        continue;
      }
      EXPECT_LT(c(i, a[static_cast<size_t>(i)]), unassigned);
      seen.push_back(a[static_cast<size_t>(i)]);
      sum += c(i, a[static_cast<size_t>(i)]);
    }
    std::sort(seen.begin(), seen.end());
    EXPECT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
    EXPECT_NEAR(sum, total, 1e-9);
  }
}

TEST(RobustAssignment, PrefersGlobalOptimumOverGreedy) {
  // Greedy takes (0,0) = 1 and leaves row 1 with 10; optimal crosses over.
  Eigen::MatrixXd c(2, 2);
  c << 1.0, 2.0, 2.0, 10.0;
  const auto a = solve_assignment(c, 100.0);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(a[1], 0);
}

TEST(RobustAssignment, GatedRowsStayUnassigned) {
  Eigen::MatrixXd c(2, 1);
  c << 5.0, 0.5;
  const auto a = solve_assignment(c, 1.0);
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[1], 0);
}

}  // namespace
}  // namespace mocaplabel::robust
