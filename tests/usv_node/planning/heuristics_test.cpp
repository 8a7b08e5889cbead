// The search heuristic must never overestimate the cost to the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "planning_test_support.hpp"
#include "usv_node/planning/dubins_curve.hpp"
#include "usv_node/planning/nonholonomic_heuristic.hpp"
#include "usv_node/planning/obstacle_heuristic.hpp"
#include "usv_node/planning/ompl_bridge.hpp"
#include "usv_node/planning/path_shortcutter.hpp"

namespace tandem::usv {
namespace {

constexpr double kRadiusM = 5.416;

// min over final headings of the Dubins length to the point: sampled, so
// at least the true minimum.
double sampled_point_distance(const Pose2& from, double x, double y, int headings) {
  double best = 1e18;
  for (int k = 0; k < headings; ++k) {
    best = std::min(best, dubins_length(from, Pose2{x, y, kTwoPi * k / headings}, kRadiusM));
  }
  return best;
}

TEST(NonholonomicHeuristic, IsTheExactCurveLengthForAGoalWithHeading) {
  auto space = std::make_shared<RobustDubinsStateSpace>(kRadiusM);
  NonholonomicHeuristic h(space, MotionModelKind::kDubins, kRadiusM);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(0, 80), ang(-kPi, kPi);
  for (int i = 0; i < 500; ++i) {
    PlanGoal goal;
    goal.pose = {pos(rng), pos(rng), ang(rng)};
    goal.heading_free = false;
    h.set_goal(goal);
    const Pose2 p{pos(rng), pos(rng), ang(rng)};
    EXPECT_NEAR(h.cost_to_go(p), dubins_length(p, goal.pose, kRadiusM), 1e-9);
  }
}

// The arc-then-straight curve is the shortest path to a point outside the
// turning circles, whatever the final heading.
TEST(NonholonomicHeuristic, ArcThenStraightIsShortestToAPoint) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pos(-40, 40), ang(-kPi, kPi);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose2 from{0, 0, ang(rng)};
    const double x = pos(rng), y = pos(rng);
    const PointCurve a = cs_curve_to_point(from, x, y, kRadiusM, 1);
    const PointCurve b = cs_curve_to_point(from, x, y, kRadiusM, -1);
    if (!a.exists || !b.exists) continue;
    const double cs = std::min(a.length_m, b.length_m);
    const double sampled = sampled_point_distance(from, x, y, 720);
    EXPECT_LE(cs, sampled + 1e-9);
    EXPECT_NEAR(cs, sampled, 0.1);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

// Heading-free goal disc: h <= the shortest curve to any point of the disc
// (sampled: disc points x final headings), near and far, inside and outside
// the turning circles.
TEST(NonholonomicHeuristic, NeverOverestimatesForAHeadingFreeGoal) {
  auto space = std::make_shared<RobustDubinsStateSpace>(kRadiusM);
  NonholonomicHeuristic h(space, MotionModelKind::kDubins, kRadiusM);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> near(-3 * kRadiusM, 3 * kRadiusM), far(-60, 60), ang(-kPi, kPi);
  for (int i = 0; i < 120; ++i) {
    PlanGoal goal;
    goal.pose = {0, 0, 0};
    goal.heading_free = true;
    goal.tolerance_m = i % 3 == 0 ? 1.5 : (i % 3 == 1 ? 2.0 : 5.0);
    h.set_goal(goal);
    const Pose2 p = i % 2 ? Pose2{near(rng), near(rng), ang(rng)} : Pose2{far(rng), far(rng), ang(rng)};
    double truth = 1e18;
    for (int ring = 0; ring <= 4; ++ring) {
      const double r = goal.tolerance_m * ring / 4.0;
      const int points = ring == 0 ? 1 : 16 * ring;
      for (int k = 0; k < points; ++k) {
        const double a = kTwoPi * k / points;
        truth = std::min(truth, sampled_point_distance(p, r * std::cos(a), r * std::sin(a), 90));
      }
    }
    EXPECT_LE(h.cost_to_go(p), truth + 1e-9) << "pose " << p.x_m << ", " << p.y_m << ", " << p.psi_rad;
  }
}

TEST(ObstacleHeuristic, IsCachedUntilTheGoalOrTheMapChanges) {
  test::OpenWater water;
  const GridCollisionChecker checker(water.field, 1.54, 0.1);
  ObstacleHeuristic h(HeuristicConfig{}, PenaltyConfig{});
  PlanGoal goal;
  goal.pose = {150, 50, 0};
  EXPECT_TRUE(h.prepare(checker, goal));
  EXPECT_FALSE(h.prepare(checker, goal));
  const double before = h.cost_to_go(20, 50);
  // Open water: within 2 % of the straight line, less a cell diagonal for
  // where start and goal lie in their cells (at the highest cost rate).
  const double straight = 130.0 - goal.tolerance_m;
  EXPECT_LE(before, straight);
  EXPECT_GE(before, straight / 1.02 - 1.5 * std::sqrt(2.0) * HeuristicConfig{}.resolution_m - 1e-9);
  water.add_box(80, 90, 10, 90);  // a wall across, with gaps at both ends
  EXPECT_FALSE(h.prepare(checker, goal));
  EXPECT_DOUBLE_EQ(h.cost_to_go(20, 50), before);  // stale until told
  h.invalidate();
  EXPECT_TRUE(h.prepare(checker, goal));
  EXPECT_GT(h.cost_to_go(20, 50), before + 20.0);  // around the wall now
  goal.pose.x_m = 160;
  EXPECT_TRUE(h.prepare(checker, goal));
  EXPECT_EQ(h.computations(), 3);
}

TEST(ObstacleHeuristic, WalledOffGoalIsUnreachable) {
  test::OpenWater water;
  water.add_box(140, 160, 40, 41);
  water.add_box(140, 160, 59, 60);
  water.add_box(140, 141, 40, 60);
  water.add_box(159, 160, 40, 60);
  const GridCollisionChecker checker(water.field, 1.54, 0.1);
  ObstacleHeuristic h(HeuristicConfig{}, PenaltyConfig{});
  PlanGoal goal;
  goal.pose = {150, 50, 0};
  h.prepare(checker, goal);
  EXPECT_FALSE(std::isfinite(h.cost_to_go(20, 50)));
  EXPECT_TRUE(std::isfinite(h.cost_to_go(148, 52)));
}

// On the scenarios: from sampled start poses, h never exceeds the cost of a
// path that reaches the goal (the planner's, searched with weight 1 and
// shortcut: an upper bound of the cheapest). Without the clearance term h
// must not exceed the path length either, on the cruise set's paths (a
// pivot can be shorter than the Dubins curve, never cheaper).
void check_scenario(const std::string& name, bool clearance_aware, int pairs) {
  test::ScenarioMap map(name);
  PlannerConfig config;
  if (!clearance_aware) {
    config.lattice.slow_turn_speed_mps = 0.0;
    config.lattice.pivot_radius_m = 0.0;
    config.lattice.astern = false;
  }
  config.search.heuristic_weight = 1.0;
  config.heuristic.clearance_aware = clearance_aware;
  config.time_budget_s = 2.0;
  PathPlanner planner(map.field, core::OtterModel(), config);
  PathShortcutter cost_of(planner.space_information()->getStateSpace(), config.motion_model, planner.turning_radius_m(),
                          SearchCost(config.penalties, config.planning_speed_mps, config.trajectory.reverse_speed_mps));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> x(0, 200), y(0, 100), a(-kPi, kPi);
  PlanRequest request = map.request();
  int compared = 0, points = 0;
  double tightest = 0.0;
  for (int tries = 0; compared < pairs && tries < 20 * pairs; ++tries) {
    request.start = {x(rng), y(rng), a(rng)};
    if (planner.collision_checker().clearance(request.start.x_m, request.start.y_m) < 0.5) continue;
    const PlanResult result = planner.plan(request);
    if (result.status != PlanStatus::kSuccess) continue;
    ++compared;
    // Every waypoint of the path against the rest of the path.
    const auto& segs = result.path.segments();
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const Path rest(std::vector<PathSegment>(segs.begin() + static_cast<long>(k), segs.end()));
      const double h = planner.lattice_planner().heuristic(segs[k].start, request.goal);
      const double bound = clearance_aware ? cost_of.cost(rest, planner.collision_checker()) : rest.length_m();
      EXPECT_LE(h, bound + 1e-9) << name << " waypoint " << k << " of a path from (" << request.start.x_m << ", "
                                 << request.start.y_m << ")";
      if (bound > 1.0) tightest = std::max(tightest, h / bound);
      ++points;
    }
  }
  EXPECT_GE(compared, pairs / 2) << name;
  std::cout << "[ heuristic ] " << name << (clearance_aware ? " (cost)" : " (length)") << ": " << points
            << " pairs, largest h / truth = " << tightest << "\n";
}

TEST(SearchHeuristic, NeverOverestimatesOnTheScenarios) {
  for (const char* name : {"paper", "dense_blocks", "harbour", "narrow_channel"}) check_scenario(name, true, 6);
}

TEST(SearchHeuristic, NeverOverestimatesTheLengthWithoutTheClearanceTerm) {
  for (const char* name : {"paper_long", "random", "sparse_blocks"}) check_scenario(name, false, 6);
}

}  // namespace
}  // namespace tandem::usv
