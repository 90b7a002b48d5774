#include "robust/assignment.hpp"

#include <algorithm>
#include <limits>

namespace mocaplabel::robust {
namespace {

// Shortest augmenting path Hungarian (Jonker-Volgenant style potentials) for
// n <= m: every row gets a column. O(n^2 m).
std::vector<int> hungarian_rows(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  return row_to_col;
}

}  // namespace

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double unassigned, double* total) {
  const Eigen::Index rows = cost.rows();
  const Eigen::Index cols = cost.cols();
  std::vector<int> out(static_cast<size_t>(rows), -1);
  if (total) *total = static_cast<double>(rows) * unassigned;
  if (rows == 0) return out;
  // One private "unassigned" column per row makes the problem square-ish and
  // lets any row opt out; gated entries cost more than opting out.
  const double blocked = unassigned * 2.0 + 1.0;
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(rows, cols + rows, blocked);
  a.leftCols(cols) = cost.cwiseMin(blocked);
  for (Eigen::Index r = 0; r < rows; ++r) a(r, cols + r) = unassigned;
  const auto assigned = hungarian_rows(a);
  double sum = 0.0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const int c = assigned[static_cast<size_t>(r)];
    if (c >= 0 && c < cols && cost(r, c) < unassigned) {
      out[static_cast<size_t>(r)] = c;
      sum += cost(r, c);
    } else {
      sum += unassigned;
    }
  }
  if (total) *total = sum;
  return out;
}

std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double unassigned) {
  return solve_assignment(cost, unassigned, nullptr);
}

}  // namespace mocaplabel::robust
