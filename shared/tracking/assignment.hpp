// Optimal assignment (the linear sum assignment problem): the Hungarian
// method in its shortest-augmenting-path form (Jonker-Volgenant style, with
// row and column potentials), O(n^2 m) for n rows and m >= n columns.
//
// The tracker uses it to give each track at most one measurement (global
// nearest neighbour) and the GOSPA metric to match true to estimated objects.
// Forbidden pairs are given a large finite cost by the caller (the tracker
// adds "no partner" columns and rows instead, so that nothing forbidden is
// ever needed in an optimal solution).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tandem::tracking {

struct AssignmentResult {
  // row_to_col[i]: the column given to row i, or -1 (only when there are
  // more rows than columns); col_to_row likewise.
  std::vector<int> row_to_col;
  std::vector<int> col_to_row;
  double cost = 0.0;  // sum of cost(i, row_to_col[i]) over assigned rows
};

// Minimum-cost assignment of a rectangular matrix of finite costs: every row
// gets a column when rows <= cols, else every column gets a row. Throws
// std::invalid_argument on a non-finite cost. An empty matrix (no rows or no
// columns) assigns nothing.
AssignmentResult solve_assignment(const Eigen::MatrixXd& cost);

}  // namespace tandem::tracking
