// The planner as usv_node uses it, on the scenarios of config/scenarios/.
#include "usv_node/planning/path_planner.hpp"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "planning_test_support.hpp"

namespace tandem::usv {
namespace {

// Rasterising a polygon marks a cell when its centre is inside, so the map's
// obstacles can fall short of the true ones by up to a cell diagonal.
constexpr double kRasterToleranceM = 0.36;
constexpr double kDenseStepM = 0.05;

class PathPlannerTest : public ::testing::Test {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};

struct Check {
  double min_field_clearance_m = std::numeric_limits<double>::infinity();
  double min_true_clearance_m = std::numeric_limits<double>::infinity();
};

// Everything that must hold for a plan, checked on dense samples of the path
// and on every sample of the trajectory.
Check check_plan(const test::ScenarioMap& map, const PathPlanner& planner, const PlanRequest& request,
                 const PlanResult& result) {
  Check c;
  const PlannerConfig& config = planner.config();
  const double half_width = config.footprint.half_width_m;
  auto look = [&](double x, double y) {
    c.min_field_clearance_m = std::min(c.min_field_clearance_m, map.field.distance(x, y) - half_width);
    c.min_true_clearance_m =
        std::min(c.min_true_clearance_m, map.snapshot.distance_to_obstacles(Eigen::Vector2d(x, y)) - half_width);
  };
  for (const Pose2& p : result.path.sample(kDenseStepM)) look(p.x_m, p.y_m);
  for (const TrajectoryPoint& p : result.trajectory) look(p.x_m, p.y_m);
  EXPECT_TRUE(planner.collision_checker().path_valid(result.path));
  // Clearance at least the safety margin (distance field), and no closer to
  // the true obstacles than the rasterisation allows.
  EXPECT_GE(c.min_field_clearance_m, config.footprint.safety_margin_m - 1e-9);
  EXPECT_GE(c.min_true_clearance_m, config.footprint.safety_margin_m - kRasterToleranceM);
  // Curvature never above the hull's: its tightest turn at the planning speed.
  const double hull_radius =
      tightest_steady_turn(core::OtterModel(), config.planning_speed_mps, TurnDerivationConfig{}).radius_m();
  EXPECT_LE(result.path.max_curvature_1pm(), 1.0 / hull_radius + 1e-9);
  const TrajectoryBuilder& builder = planner.trajectory_builder();
  for (const TrajectoryPoint& p : result.trajectory) {
    EXPECT_LE(std::abs(p.r_radps), builder.limits().max_yaw_rate_radps + 1e-9);
    EXPECT_LE(std::hypot(p.u_mps, p.v_mps), config.planning_speed_mps + 1e-9);
  }
  // From the start to the goal.
  EXPECT_LT(distance_m(result.path.start(), request.start), 1e-9);
  EXPECT_LE(distance_m(result.path.end(), request.goal.pose), request.goal.tolerance_m + 1e-6);
  if (!result.trajectory.empty()) {
    EXPECT_NEAR(result.trajectory.front().x_m, request.start.x_m, 1e-9);
    EXPECT_LE(std::hypot(result.trajectory.back().x_m - request.goal.pose.x_m,
                         result.trajectory.back().y_m - request.goal.pose.y_m),
              request.goal.tolerance_m + 1e-6);
  }
  return c;
}

TEST_F(PathPlannerTest, FindsACollisionFreePathInEveryScenario) {
  for (const char* name : test::kScenarioNames) {
    SCOPED_TRACE(name);
    test::ScenarioMap map(name);
    PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
    const PlanRequest request = map.request();
    const PlanResult result = planner.plan(request);
    ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
    ASSERT_FALSE(result.path.empty());
    ASSERT_FALSE(result.trajectory.empty());
    const Check c = check_plan(map, planner, request, result);
    std::cout << "[ scenario ] " << name << ": " << result.path.length_m() << " m, " << result.path.segments().size()
              << " segments, " << result.expansions << " expansions, " << result.total_time_s * 1e3 << " ms, clearance "
              << c.min_field_clearance_m << " m (map) " << c.min_true_clearance_m << " m (true), "
              << result.trajectory.back().t_s << " s\n";
  }
}

TEST_F(PathPlannerTest, IsDeterministic) {
  test::ScenarioMap map("random");
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  const PlanResult a = planner.plan(map.request());
  planner.map_changed();
  const PlanResult b = planner.plan(map.request());
  ASSERT_EQ(a.path.segments().size(), b.path.segments().size());
  EXPECT_EQ(a.path.length_m(), b.path.length_m());
  EXPECT_EQ(a.expansions, b.expansions);
}

TEST_F(PathPlannerTest, ReplansWhenAnObstacleAppearsOnThePath) {
  test::ScenarioMap map("sparse_blocks");
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  const PlanRequest request = map.request();
  const PlanResult first = planner.plan(request);
  ASSERT_EQ(first.status, PlanStatus::kSuccess);
  EXPECT_FALSE(planner.plan(request).heuristic_recomputed);  // cached for the same goal and map
  // A 6 x 6 m block in the middle of the path.
  const Pose2 mid = first.path.pose_at(0.5 * first.path.length_m());
  const core::GridGeometry& g = map.geometry;
  for (int iy = g.cell_y(mid.y_m - 3.0); iy <= g.cell_y(mid.y_m + 3.0); ++iy) {
    for (int ix = g.cell_x(mid.x_m - 3.0); ix <= g.cell_x(mid.x_m + 3.0); ++ix) map.grid.set_occupied(ix, iy, true);
  }
  map.field.compute(map.grid);
  EXPECT_FALSE(planner.collision_checker().path_valid(first.path));  // the old path is blocked now
  planner.map_changed();
  const PlanResult second = planner.plan(request);
  ASSERT_EQ(second.status, PlanStatus::kSuccess) << second.reason;
  EXPECT_TRUE(second.heuristic_recomputed);
  EXPECT_TRUE(planner.collision_checker().path_valid(second.path));
  double closest = std::numeric_limits<double>::infinity();
  for (const Pose2& p : second.path.sample(kDenseStepM)) closest = std::min(closest, distance_m(p, mid));
  EXPECT_GT(closest, 3.0 + planner.config().footprint.inflation_radius_m() - 0.5);
}

// A start inside the safety margin (an obstacle came closer) plans out of
// it with the clearance it has, never closer to the obstacle than that;
// without the escape it fails, and a start touching the hull fails anyway.
TEST_F(PathPlannerTest, AStartInsideTheMarginEscapesWithTheClearanceItHas) {
  test::ScenarioMap map("paper");
  PlanRequest r = map.request();
  // East of the first block (centre (38, 50)), 1.0 m from it, heading east.
  double y = 50.0;
  while (map.field.distance(38.0, y) < 1.0) y += 0.01;
  r.start = {38.0, y, 1.5707963};
  const PlannerConfig config;
  ASSERT_LT(map.field.distance(38.0, y), config.footprint.inflation_radius_m());
  PathPlanner planner(map.field, core::OtterModel(), config);
  const PlanResult escaped = planner.plan(r);
  ASSERT_TRUE(escaped.ok()) << escaped.reason;
  double closest = std::numeric_limits<double>::infinity();
  for (const Pose2& p : escaped.path.sample(kDenseStepM)) {
    closest = std::min(closest, map.field.distance(p.x_m, p.y_m));
  }
  EXPECT_GT(closest, 1.0 - 0.1) << "hardly closer than the start was";
  EXPECT_GT(closest, config.footprint.half_width_m + config.escape_min_clearance_m);
  PlannerConfig strict;
  strict.escape_min_clearance_m = -1.0;  // no escape
  PathPlanner no_escape(map.field, core::OtterModel(), strict);
  EXPECT_EQ(no_escape.plan(r).status, PlanStatus::kStartInCollision);
  while (map.field.distance(38.0, y) > 0.6) y -= 0.01;  // within half-width + 0.1 of the block
  r.start = {38.0, y, 1.5707963};
  EXPECT_EQ(planner.plan(r).status, PlanStatus::kStartInCollision);
}

TEST_F(PathPlannerTest, ReportsEveryFailureWithAReason) {
  test::ScenarioMap map("paper");
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  const PlanRequest good = map.request();
  auto expect = [&](PlanRequest r, PlanStatus status) {
    const PlanResult result = planner.plan(r);
    EXPECT_EQ(result.status, status) << result.reason;
    EXPECT_FALSE(result.reason.empty());
    EXPECT_FALSE(result.ok());
    return result;
  };
  PlanRequest r = good;
  r.start = {38.0, 50.0, 0.0};  // inside a block
  expect(r, PlanStatus::kStartInCollision);
  r = good;
  r.start = {-5.0, 50.0, 0.0};
  expect(r, PlanStatus::kStartOutsideMap);
  r = good;
  r.goal.pose = {52.0, 58.0, 0.0};  // inside a block
  expect(r, PlanStatus::kGoalInCollision);
  r = good;
  r.goal.pose = {70.0, 130.0, 0.0};
  const PlanResult outside = expect(r, PlanStatus::kGoalOutsideMap);
  EXPECT_NE(outside.reason.find("outside the map"), std::string::npos);
  r = good;
  r.goal.pose.x_m = std::numeric_limits<double>::quiet_NaN();
  expect(r, PlanStatus::kInvalidRequest);
  EXPECT_TRUE(planner.plan(good).ok());  // and the planner keeps working
}

TEST_F(PathPlannerTest, NoPathWithinTheBudgetGivesTheBestPartialPath) {
  test::ScenarioMap map("paper");
  PlannerConfig config;
  config.search.heuristic_weight = 1.0;  // plain A*: thousands of expansions here
  PathPlanner planner(map.field, core::OtterModel(), config);
  PlanRequest request = map.request();
  request.time_budget_s = 1e-4;
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.status, PlanStatus::kTimeBudgetExceeded) << result.reason;
  EXPECT_TRUE(result.partial());
  EXPECT_NE(result.reason.find("time budget"), std::string::npos);
  ASSERT_FALSE(result.path.empty());
  EXPECT_FALSE(result.trajectory.empty());
  EXPECT_TRUE(planner.collision_checker().path_valid(result.path));
  // Partial, but on its way: closer to the goal than the start is.
  EXPECT_LT(distance_m(result.path.end(), request.goal.pose), distance_m(request.start, request.goal.pose));
}

TEST_F(PathPlannerTest, NodeLimitGivesAPartialPath) {
  test::ScenarioMap map("paper");
  PlannerConfig config;
  config.search.max_expansions = 20;
  config.search.heuristic_weight = 1.0;
  PathPlanner planner(map.field, core::OtterModel(), config);
  const PlanResult result = planner.plan(map.request());
  EXPECT_EQ(result.status, PlanStatus::kNodeLimitReached) << result.reason;
  EXPECT_FALSE(result.path.empty());
}

TEST_F(PathPlannerTest, WalledOffGoalHasNoPath) {
  test::OpenWater water;
  water.add_box(140, 160, 40, 41);
  water.add_box(140, 160, 59, 60);
  water.add_box(140, 141, 40, 60);
  water.add_box(159, 160, 40, 60);
  PathPlanner planner(water.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request;
  request.start = {20, 50, 0};
  request.goal.pose = {150, 50, 0};
  const PlanResult result = planner.plan(request);
  EXPECT_EQ(result.status, PlanStatus::kNoPathExists) << result.reason;
  EXPECT_NE(result.reason.find("walled off"), std::string::npos);
  EXPECT_TRUE(result.partial());
}

TEST_F(PathPlannerTest, AlreadyAtTheGoal) {
  test::OpenWater water;
  PathPlanner planner(water.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request;
  request.start = {50, 50, 1.0};
  request.goal.pose = {51, 50, 0};
  const PlanResult result = planner.plan(request);
  EXPECT_EQ(result.status, PlanStatus::kAlreadyAtGoal);
  EXPECT_TRUE(result.ok());
  ASSERT_EQ(result.trajectory.size(), 1u);
  EXPECT_EQ(result.trajectory.front().x_m, 50.0);
}

TEST_F(PathPlannerTest, GoalWithAHeadingIsReachedWithThatHeading) {
  test::ScenarioMap map("sparse_blocks");
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request = map.request();
  request.goal.heading_free = false;
  request.goal.pose.psi_rad = -2.0;  // arrive heading back south-west
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
  EXPECT_LE(std::abs(wrap_angle(result.path.end().psi_rad + 2.0)), request.goal.heading_tolerance_rad + 1e-6);
  check_plan(map, planner, request, result);
}

TEST_F(PathPlannerTest, StartsFromTheVesselsSpeed) {
  test::ScenarioMap map("sparse_blocks");
  PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request = map.request();
  request.start_speed_mps = 1.5;
  const PlanResult result = planner.plan(request);
  ASSERT_TRUE(result.ok());
  EXPECT_NEAR(result.trajectory.front().u_mps, 1.5, 1e-9);
}

// Facing a wall in a slot too narrow to turn in: with the cruise set alone
// there is no way out; the hull's whole repertoire (the default) turns on
// the spot or backs out, and so does Reeds-Shepp.
TEST_F(PathPlannerTest, TheRepertoireAndReedsSheppLeaveADeadEnd) {
  test::OpenWater water;
  water.add_box(60, 100, 44, 45);  // the slot's walls, 8 m apart (6.9 m free)
  water.add_box(60, 100, 53, 54);
  water.add_box(100, 101, 44, 54);  // its end
  PlanRequest request;
  request.start = {94, 49.5, 0.0};  // 6 m from the end, heading into it
  request.goal.pose = {150, 20, 0};
  request.time_budget_s = 2.0;
  PlannerConfig cruise_only;
  cruise_only.lattice.slow_turn_speed_mps = 0.0;
  cruise_only.lattice.pivot_radius_m = 0.0;
  cruise_only.lattice.astern = false;
  PathPlanner ahead_only(water.field, core::OtterModel(), cruise_only);
  const PlanResult stuck = ahead_only.plan(request);
  EXPECT_FALSE(stuck.ok());
  EXPECT_TRUE(stuck.partial());

  PathPlanner repertoire(water.field, core::OtterModel(), PlannerConfig{});
  const PlanResult turned = repertoire.plan(request);
  ASSERT_EQ(turned.status, PlanStatus::kSuccess) << turned.reason;
  EXPECT_GT(turned.path.length_of(Manoeuvre::kPivot) + turned.path.length_of(Manoeuvre::kAstern) +
                turned.path.length_of(Manoeuvre::kSlowTurn),
            0.0);
  EXPECT_TRUE(repertoire.collision_checker().path_valid(turned.path));

  PlannerConfig config;
  config.motion_model = MotionModelKind::kReedsShepp;
  PathPlanner planner(water.field, core::OtterModel(), config);
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
  EXPECT_TRUE(planner.collision_checker().path_valid(result.path));
  bool astern = false;
  for (const TrajectoryPoint& p : result.trajectory) astern |= p.u_mps < -0.05;
  EXPECT_TRUE(astern);
}

// A slot too narrow to pivot round in (4.6 m between the walls: a 1.5 m wide
// lane for the hull's centre, a half turn on the spot sweeps 2 m): the
// search backs out (and pivots where it has room), and the trajectory sails
// it astern.
TEST_F(PathPlannerTest, TheRepertoireBacksOutOfASlotTooNarrowToPivotIn) {
  test::OpenWater water;
  water.add_box(60, 100, 46, 47);  // walls 4.6 m apart
  water.add_box(60, 100, 51.6, 52.6);
  water.add_box(100, 101, 46, 52.6);  // the slot's end
  PlanRequest request;
  request.start = {94, 49.3, 0.0};  // 6 m from the end, heading into it
  request.goal.pose = {150, 20, 0};
  request.time_budget_s = 2.0;
  PathPlanner planner(water.field, core::OtterModel(), PlannerConfig{});
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
  EXPECT_GT(result.path.length_of(Manoeuvre::kAstern), 2.0) << result.reason;
  EXPECT_GE(result.path.direction_changes(), 1);
  EXPECT_TRUE(planner.collision_checker().path_valid(result.path));
  bool astern = false;
  for (const TrajectoryPoint& p : result.trajectory) astern |= p.u_mps < -0.05;
  EXPECT_TRUE(astern);
}

// Where the cruise turns get through, the search keeps to them: the slow
// manoeuvres cost their time, energy and speed changes.
TEST_F(PathPlannerTest, TheScenariosAreSailedWithTheCruiseSetAlone) {
  for (const char* name : {"paper", "paper_long", "sparse_blocks", "dense_blocks", "narrow_channel", "harbour",
                           "crossing_vessels", "random"}) {
    SCOPED_TRACE(name);
    test::ScenarioMap map(name);
    PathPlanner planner(map.field, core::OtterModel(), PlannerConfig{});
    const PlanResult result = planner.plan(map.request());
    ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
    EXPECT_EQ(result.path.length_of(Manoeuvre::kCruise), result.path.length_m()) << result.reason;
  }
}

TEST_F(PathPlannerTest, ReedsSheppPlansTheScenariosToo) {
  PlannerConfig config;
  config.motion_model = MotionModelKind::kReedsShepp;
  for (const char* name : {"paper", "harbour", "dense_blocks"}) {
    SCOPED_TRACE(name);
    test::ScenarioMap map(name);
    PathPlanner planner(map.field, core::OtterModel(), config);
    const PlanRequest request = map.request();
    const PlanResult result = planner.plan(request);
    ASSERT_EQ(result.status, PlanStatus::kSuccess) << result.reason;
    check_plan(map, planner, request, result);
  }
}

}  // namespace
}  // namespace tandem::usv
