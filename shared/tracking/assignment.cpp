#include "shared/tracking/assignment.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace tandem::tracking {
namespace {

// Rows <= columns: every row is assigned. u, v: the row and column
// potentials; p[j]: the row (1-based, 0: none) holding column j (1-based);
// column 0 is the virtual start of each augmenting path.
std::vector<int> assign_rows(const Eigen::MatrixXd& a) {
  const std::size_t n = static_cast<std::size_t>(a.rows());
  const std::size_t m = static_cast<std::size_t>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  std::vector<char> used(m + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = a(static_cast<Eigen::Index>(i0 - 1), static_cast<Eigen::Index>(j - 1)) - u[i0] - v[j];
        if (reduced < minv[j]) {
          minv[j] = reduced;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {  // flip the augmenting path
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (std::size_t j = 1; j <= m; ++j) {
    if (p[j] != 0) row_to_col[p[j] - 1] = static_cast<int>(j - 1);
  }
  return row_to_col;
}

}  // namespace

AssignmentResult solve_assignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw std::invalid_argument("solve_assignment: a cost is not finite");
  const std::size_t n = static_cast<std::size_t>(cost.rows());
  const std::size_t m = static_cast<std::size_t>(cost.cols());
  AssignmentResult r;
  r.row_to_col.assign(n, -1);
  r.col_to_row.assign(m, -1);
  if (n == 0 || m == 0) return r;
  if (n <= m) {
    r.row_to_col = assign_rows(cost);
    for (std::size_t i = 0; i < n; ++i) r.col_to_row[static_cast<std::size_t>(r.row_to_col[i])] = static_cast<int>(i);
  } else {
    r.col_to_row = assign_rows(cost.transpose());
    for (std::size_t j = 0; j < m; ++j) r.row_to_col[static_cast<std::size_t>(r.col_to_row[j])] = static_cast<int>(j);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (r.row_to_col[i] >= 0) r.cost += cost(static_cast<Eigen::Index>(i), r.row_to_col[i]);
  }
  return r;
}

}  // namespace tandem::tracking
