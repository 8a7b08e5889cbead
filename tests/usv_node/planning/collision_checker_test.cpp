#include "usv_node/planning/collision_checker.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planning_test_support.hpp"

namespace tandem::usv {
namespace {

constexpr double kRadiusM = 1.54;
constexpr double kMinStepM = 0.1;

TEST(GridCollisionChecker, PositionsInsideOutsideAndNearObstacles) {
  test::OpenWater water(50.0, 50.0);
  water.add_box(20.0, 30.0, 20.0, 30.0);
  const GridCollisionChecker checker(water.field, kRadiusM, kMinStepM);
  EXPECT_TRUE(checker.valid(10.0, 10.0));
  EXPECT_FALSE(checker.valid(25.0, 25.0));  // inside the box
  EXPECT_FALSE(checker.valid(19.0, 25.0));  // 1 m from it
  EXPECT_TRUE(checker.valid(17.5, 25.0));   // 2.5 m from it
  EXPECT_FALSE(checker.valid(-1.0, 10.0));  // off the map
  EXPECT_FALSE(checker.valid(0.5, 10.0));   // the edge is a wall
  EXPECT_LT(checker.clearance(25.0, 25.0), 0.0);
  EXPECT_NEAR(checker.clearance(10.0, 10.0), water.field.distance(10.0, 10.0) - kRadiusM, 1e-12);
}

// A segment accepted by the checker is valid at every point (dense check),
// and one the dense check rejects is never accepted.
TEST(GridCollisionChecker, SegmentCheckIsExactUpToItsConservatism) {
  test::ScenarioMap map("dense_blocks");
  const GridCollisionChecker checker(map.field, kRadiusM, kMinStepM);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.0, 200.0), y(0.0, 100.0), a(-kPi, kPi), len(0.5, 30.0), rate(-0.2, 0.2);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    PathSegment seg{Pose2{x(rng), y(rng), a(rng)}, len(rng), i % 3 ? rate(rng) : 0.0,
                    i % 5 ? Direction::kForward : Direction::kReverse};
    if (!checker.valid(seg.start.x_m, seg.start.y_m)) continue;
    double min_dense = 1e9;
    for (double s = 0.0; s <= seg.length_m; s += 0.01) {
      const Pose2 p = seg.pose_at(s);
      min_dense = std::min(min_dense, checker.clearance(p.x_m, p.y_m));
    }
    const bool ok = checker.segment_valid(seg);
    if (ok) {
      ++accepted;
      EXPECT_GE(min_dense, 0.0) << "accepted a segment that touches an obstacle";
    } else {
      ++rejected;
      // Rejected only when something comes within the conservatism.
      EXPECT_LT(min_dense, 1.5 * kMinStepM);
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace tandem::usv
