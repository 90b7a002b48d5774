// Optimal one-to-one assignment of rows (markers) to columns (points) with
// the option of leaving a row unassigned at a fixed cost: the gated Hungarian
// step of the robust labeler. Small dense matrices only (tens of rows).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mocaplabel::robust {

// cost is rows x cols (any shape). Returns, per row, the assigned column or
// -1 when leaving the row unassigned (cost `unassigned`) is cheaper. Entries
// at or above `unassigned` are never chosen (that is the gate). The total
// cost of assigned entries plus `unassigned` per unassigned row is minimal.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double unassigned);

// Same, also returning the minimal total cost.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double unassigned, double* total);

}  // namespace mocaplabel::robust
