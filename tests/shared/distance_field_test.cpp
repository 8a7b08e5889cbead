#include "shared/core/distance_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tandem::core {
namespace {

GridGeometry small() { return GridGeometry::covering(0, 20, 0, 10, 0.25); }

TEST(OccupancyGrid, LogOddsHitsAndMissesClearMovedObstacles) {
  OccupancyGrid grid(small());
  EXPECT_FALSE(grid.occupied(10, 10));
  grid.hit(10, 10);
  EXPECT_TRUE(grid.occupied(10, 10));
  EXPECT_TRUE(grid.take_changed());
  for (int i = 0; i < 20; ++i) grid.hit(10, 10);
  EXPECT_FLOAT_EQ(grid.log_odds(10, 10), grid.params().max);  // clamped
  int misses = 0;
  while (grid.occupied(10, 10)) {
    grid.miss(10, 10);
    ++misses;
  }
  EXPECT_LE(misses, 10);  // clamping bounds how long an old obstacle lingers
  grid.hit(-1, 3);        // outside: ignored
  EXPECT_EQ(grid.geometry().cell_x(0.3), 1);
  EXPECT_EQ(grid.geometry().cell_y(-0.1), -1);
}

// Against brute force on random obstacles.
TEST(DistanceField, IsTheExactEuclideanDistanceBetweenCellCentres) {
  const GridGeometry g = GridGeometry::covering(0, 15, 0, 7.5, 0.25);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> px(0, g.size_x - 1), py(0, g.size_y - 1);
  std::vector<std::uint8_t> mask(g.cells(), 0);
  std::vector<std::pair<int, int>> occupied;
  for (int i = 0; i < 40; ++i) {
    const int x = px(rng), y = py(rng);
    mask[g.index(x, y)] = 1;
    occupied.push_back({x, y});
  }
  DistanceField field(g, 100.0, false);
  field.compute(mask);
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      double best = 1e9;
      for (auto [x, y] : occupied) best = std::min(best, std::hypot(ix - x, iy - y) * 0.25);
      ASSERT_NEAR(field.cell_distance(ix, iy), best, 1e-4) << ix << "," << iy;
    }
  }
}

// The cap is exact: below it every distance is the brute-force one, above it
// the cap, with the area's edge a wall (the planner's setting).
TEST(DistanceField, BelowTheCapExactAboveItTheCap) {
  const GridGeometry g = GridGeometry::covering(0, 30, 0, 12, 0.25);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> px(0, g.size_x - 1), py(0, g.size_y - 1);
  std::vector<std::uint8_t> mask(g.cells(), 0);
  std::vector<std::pair<int, int>> occupied;
  for (int i = 0; i < 6; ++i) {
    const int x = px(rng), y = py(rng);
    mask[g.index(x, y)] = 1;
    occupied.push_back({x, y});
  }
  for (int x = -1; x <= g.size_x; ++x) occupied.push_back({x, -1}), occupied.push_back({x, g.size_y});
  for (int y = -1; y <= g.size_y; ++y) occupied.push_back({-1, y}), occupied.push_back({g.size_x, y});
  const double cap = 2.3;
  DistanceField field(g, cap, true);
  field.compute(mask);
  int capped = 0;
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      double best = 1e9;
      for (auto [x, y] : occupied) best = std::min(best, std::hypot(ix - x, iy - y) * 0.25);
      capped += best > cap ? 1 : 0;
      ASSERT_NEAR(field.cell_distance(ix, iy), std::min(best, cap), 1e-4) << ix << "," << iy;
    }
  }
  EXPECT_GT(capped, 100);  // the cap mattered
}

TEST(DistanceField, TheAreaEdgeIsAWallAndInterpolationHasAGradient) {
  const GridGeometry g = small();
  DistanceField field(g, 50.0, true);
  field.compute(std::vector<std::uint8_t>(g.cells(), 0));
  // Centre of the first cell: one cell from the wall.
  EXPECT_NEAR(field.cell_distance(0, 20), 0.25, 1e-6);
  EXPECT_NEAR(field.cell_distance(40, 20), 5.0, 1e-6);  // 20 cells from the y = 10 m wall
  Eigen::Vector2d grad;
  const double d = field.distance(10.0, 3.0, &grad);
  EXPECT_NEAR(d, 3.125, 1e-6);  // to the centre of the first cell outside, at y = -0.125
  EXPECT_NEAR(grad.x(), 0.0, 1e-6);
  EXPECT_NEAR(grad.y(), 1.0, 1e-6);  // farther from the y = 0 wall as y grows
  // The gradient agrees with finite differences away from cell boundaries.
  const double h = 1e-4;
  EXPECT_NEAR((field.distance(10.0, 3.0 + h) - field.distance(10.0, 3.0 - h)) / (2 * h), grad.y(), 1e-6);
}

TEST(DistanceField, NoObstaclesMeansTheCap) {
  const GridGeometry g = small();
  DistanceField field(g, 7.0, false);
  field.compute(std::vector<std::uint8_t>(g.cells(), 0));
  EXPECT_FLOAT_EQ(field.cell_distance(5, 5), 7.0f);
}

}  // namespace
}  // namespace tandem::core
