#include "shared/tracking/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace tandem::tracking {
namespace {

// The least total cost over every way of giving min(rows, cols) rows
// distinct columns, by enumeration.
double brute_force(const Eigen::MatrixXd& c) {
  const bool transpose = c.rows() > c.cols();
  const Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // the first rows() entries of each permutation are the rows' columns
    double sum = 0.0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) sum += a(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

void expect_valid(const Eigen::MatrixXd& c, const AssignmentResult& r) {
  ASSERT_EQ(r.row_to_col.size(), static_cast<std::size_t>(c.rows()));
  ASSERT_EQ(r.col_to_row.size(), static_cast<std::size_t>(c.cols()));
  std::size_t assigned = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < r.row_to_col.size(); ++i) {
    const int j = r.row_to_col[i];
    if (j < 0) continue;
    ++assigned;
    EXPECT_EQ(r.col_to_row[static_cast<std::size_t>(j)], static_cast<int>(i));
    sum += c(static_cast<Eigen::Index>(i), j);
  }
  EXPECT_EQ(assigned, static_cast<std::size_t>(std::min(c.rows(), c.cols())));
  EXPECT_NEAR(r.cost, sum, 1e-9);
}

TEST(Assignment, AgreesWithBruteForceOnRandomSquareAndRectangularMatrices) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 20.0);
  std::uniform_int_distribution<int> size(1, 7);
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (Eigen::Index i = 0; i < c.rows(); ++i) {
      for (Eigen::Index j = 0; j < c.cols(); ++j) c(i, j) = trial % 4 == 0 ? std::round(u(rng) / 5.0) : u(rng);
    }
    const AssignmentResult r = solve_assignment(c);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << "\n" << c);
    expect_valid(c, r);
    EXPECT_NEAR(r.cost, brute_force(c), 1e-9);
  }
}

TEST(Assignment, TakesTheGloballyCheapestNotTheGreedyPairs) {
  // Greedy would take (0, 0) at 1 and then (1, 1) at 100; the optimum is 2 + 3.
  Eigen::MatrixXd c(2, 2);
  c << 1.0, 2.0, 3.0, 100.0;
  const AssignmentResult r = solve_assignment(c);
  EXPECT_EQ(r.row_to_col, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(r.cost, 5.0);
}

TEST(Assignment, MoreRowsThanColumnsLeavesTheDearestRowsOut) {
  Eigen::MatrixXd c(3, 1);
  c << 4.0, 1.0, 9.0;
  const AssignmentResult r = solve_assignment(c);
  EXPECT_EQ(r.row_to_col, (std::vector<int>{-1, 0, -1}));
  EXPECT_EQ(r.col_to_row, (std::vector<int>{1}));
  EXPECT_DOUBLE_EQ(r.cost, 1.0);
}

TEST(Assignment, EmptyMatricesAssignNothingAndNonFiniteCostsAreRefused) {
  const AssignmentResult none = solve_assignment(Eigen::MatrixXd(0, 3));
  EXPECT_TRUE(none.row_to_col.empty());
  EXPECT_EQ(none.col_to_row, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(none.cost, 0.0);
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(2, 2);
  c(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
  c(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_assignment(c), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::tracking
