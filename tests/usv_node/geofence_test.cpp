// The operating area is a geofence: no plan takes the hull outside it, even
// where the grid's margin beyond the area would let it round a wall's end.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "usv_node/planning_worker.hpp"

namespace tandem::usv {
namespace {

// 100 x 60 m; a wall across it at x = 50 from y = 0 to `wall_end_y`.
PlanningWorkerConfig area_with_wall(bool geofence) {
  PlanningWorkerConfig c;
  c.area = {0.0, 100.0, 0.0, 60.0};
  c.map.geofence = geofence;
  c.optimise = false;
  return c;
}

CloudInput wall_to(double wall_end_y) {
  CloudInput c;
  for (double y = -5.0; y <= wall_end_y; y += 0.2) {
    for (double x = 49.0; x <= 51.0; x += 0.2) c.points_m.emplace_back(x, y);
  }
  c.observed_region_m = {{-5, -5}, {105, -5}, {105, 65}, {-5, 65}};
  return c;
}

// Any heading, within 2 m.
PlanGoal goal_at(double x, double y) {
  PlanGoal goal;
  goal.pose = {x, y, 0.0};
  goal.heading_free = true;
  goal.tolerance_m = 2.0;
  return goal;
}

// Goal 1 set, one step of the worker, and what it made of it.
std::optional<PlanUpdate> plan_to(PlanningWorker& worker, const PlanGoal& goal) {
  worker.set_goal(1, goal);
  worker.step();
  return worker.take_plan();
}

std::optional<PlanUpdate> plan_across(bool geofence, double wall_end_y) {
  static const core::OtterModel model;
  auto worker = PlanningWorker::synchronous(area_with_wall(geofence), model);
  worker->add_cloud(wall_to(wall_end_y));
  worker->update_vessel({20.0, 30.0, 0.0}, 0.0);
  return plan_to(*worker, goal_at(80.0, 30.0));
}

// The farthest any point of the path lies outside the area (0: inside).
double farthest_outside_m(const PlanUpdate& plan) {
  double worst = 0.0;
  for (const auto& p : plan.result.path.sample(0.2)) {
    worst = std::max({worst, -p.x_m, p.x_m - 100.0, -p.y_m, p.y_m - 60.0});
  }
  return worst;
}

TEST(Geofence, AWallEndingAtTheAreasEdgeIsNotRoundedOutsideIt) {
  // Without the fence the map's 5 m margin beyond the area is water: the
  // path rounds the wall's end outside the area.
  const auto unfenced = plan_across(false, 60.0);
  ASSERT_TRUE(unfenced && unfenced->result.ok()) << (unfenced ? unfenced->result.reason : "no update");
  EXPECT_GT(farthest_outside_m(*unfenced), 0.5);
  // With it the wall closes the area: no path, and none outside it.
  const auto fenced = plan_across(true, 60.0);
  ASSERT_TRUE(fenced.has_value());
  EXPECT_FALSE(fenced->result.ok()) << "a path through " << farthest_outside_m(*fenced) << " m outside the area";
}

TEST(Geofence, AGapInsideTheAreaIsStillSailedThroughAndTheHullStaysInside) {
  // The wall ends 8 m short of the edge: the gap is inside the area.
  const auto plan = plan_across(true, 52.0);
  ASSERT_TRUE(plan && plan->result.ok()) << (plan ? plan->result.reason : "no update");
  EXPECT_EQ(farthest_outside_m(*plan), 0.0);
  // And the whole hull, not only its centre: the path keeps the inflation
  // radius from the edge.
  const double inflation = area_with_wall(true).planner.footprint.inflation_radius_m();
  for (const auto& p : plan->result.path.sample(0.2)) EXPECT_LE(p.y_m, 60.0 - inflation + 0.3);
}

// A goal's own operating area replaces the configured one: a goal outside
// the configured map is planned for once the map covers the new area, and
// the fence is then the new area's edge.
TEST(OperatingArea, AGoalsAreaLargerThanTheConfiguredMapIsMappedAndPlannedIn) {
  static const core::OtterModel model;
  PlanningWorkerConfig c;
  c.area = {0.0, 200.0, 0.0, 100.0};
  c.optimise = false;
  auto worker = PlanningWorker::synchronous(c, model);
  worker->update_vessel({20.0, 75.0, 0.0}, 0.0);
  const PlanGoal goal = goal_at(300.0, 120.0);
  const auto outside = plan_to(*worker, goal);
  ASSERT_TRUE(outside.has_value());
  EXPECT_EQ(outside->result.status, PlanStatus::kGoalOutsideMap);

  worker->set_area({0.0, 400.0, 0.0, 150.0});
  const auto inside = plan_to(*worker, goal);
  ASSERT_TRUE(inside && inside->result.ok()) << (inside ? inside->result.reason : "no update");
  EXPECT_EQ(worker->area().x_max_m, 400.0);
  // About 600 MiB per km^2 at 0.25 m: 0.06 km^2 plus the margin.
  const double mib = PlanningWorker::map_bytes_for(worker->area(), c.map) / 1048576.0;
  EXPECT_GT(mib, 30.0);
  EXPECT_LT(mib, 60.0);
}

// usv_node's planning speed (a 6.7 m cruise turning radius), with the hull's
// whole repertoire or with the cruise set alone.
PlanningWorkerConfig boxed_in_config(bool repertoire) {
  PlanningWorkerConfig c = area_with_wall(true);
  c.planner.planning_speed_mps = 1.9;
  if (!repertoire) {
    c.planner.lattice.slow_turn_speed_mps = 0.0;
    c.planner.lattice.pivot_radius_m = 0.0;
    c.planner.lattice.astern = false;
  }
  return c;
}

CloudInput blocks(const std::vector<std::array<double, 4>>& boxes) {  // x0, x1, y0, y1
  CloudInput c;
  for (const auto& b : boxes) {
    for (double y = b[2]; y <= b[3] + 1e-9; y += 0.2) {
      for (double x = b[0]; x <= b[1] + 1e-9; x += 0.2) c.points_m.emplace_back(x, y);
    }
  }
  c.observed_region_m = {{-5, -5}, {105, -5}, {105, 65}, {-5, 65}};
  return c;
}

// Plans from `start` among `boxes` with and without the repertoire: the
// cruise set alone cannot leave; the whole repertoire does, by the
// manoeuvres beyond the cruise set, and stays inside the area.
void leaves_only_with_the_repertoire(const std::vector<std::array<double, 4>>& boxes, const Pose2& start,
                                     const PlanGoal& goal) {
  static const core::OtterModel model;
  for (const bool repertoire : {false, true}) {
    SCOPED_TRACE(repertoire ? "whole repertoire" : "cruise set only");
    auto worker = PlanningWorker::synchronous(boxed_in_config(repertoire), model);
    const CloudInput cloud = blocks(boxes);
    for (int hit = 0; hit < 2; ++hit) worker->add_cloud(cloud);
    worker->update_vessel(start, 0.0);
    const auto plan = plan_to(*worker, goal);
    ASSERT_TRUE(plan.has_value());
    EXPECT_EQ(plan->result.ok(), repertoire) << plan->result.reason;
    if (!repertoire) continue;
    const Path& path = plan->result.path;
    const double beyond_cruise =
        path.length_of(Manoeuvre::kPivot) + path.length_of(Manoeuvre::kAstern) + path.length_of(Manoeuvre::kSlowTurn);
    EXPECT_GT(beyond_cruise, 0.0) << plan->result.reason;
    EXPECT_NE(plan->result.reason.find("with"), std::string::npos) << plan->result.reason;
    EXPECT_EQ(farthest_outside_m(*plan), 0.0);
    // The trajectory slows for them: somewhere it sails at most the slow speed.
    double slowest = 1e9;
    for (const auto& p : plan->result.trajectory) {
      if (p.t_s > 5.0) slowest = std::min(slowest, std::hypot(p.u_mps, p.v_mps));
    }
    EXPECT_LT(slowest, 0.8);
  }
}

// Started 4 m in front of a wall across its bow: the cruise turn (6.7 m
// radius) cannot turn away; the search pivots or backs out by itself.
TEST(BoxedIn, AStartFacingAWallPivotsOrBacksOutByItself) {
  leaves_only_with_the_repertoire({{24.0, 26.0, 15.0, 45.0}}, {20.0, 30.0, 0.0}, goal_at(80.0, 30.0));
}

// Started 5 m from the end of a bay 8 m wide (the cruise U-turn needs about
// 16 m), heading into it: the search turns on the spot or backs out.
TEST(BoxedIn, AStartInABayNarrowerThanTheTurningCircleTurnsAndLeaves) {
  leaves_only_with_the_repertoire({{30.0, 61.0, 25.0, 26.0}, {30.0, 61.0, 34.0, 35.0}, {60.0, 61.0, 25.0, 35.0}},
                                  {55.0, 30.0, 0.0}, goal_at(10.0, 30.0));
}

// An unreachable goal (walled off by the fence-to-fence wall) fails once
// with its reason; the map then changes with every cloud, and the worker
// tries again after 1, 2, 4, ... changes, not at each one.
TEST(PlanningFailure, AnUnreachableGoalSettlesInsteadOfReplanningAtEveryCloud) {
  static const core::OtterModel model;
  auto worker = PlanningWorker::synchronous(area_with_wall(true), model);
  worker->add_cloud(wall_to(60.0));
  worker->update_vessel({20.0, 30.0, 0.0}, 0.0);
  const auto first = plan_to(*worker, goal_at(80.0, 30.0));
  ASSERT_TRUE(first.has_value());
  ASSERT_FALSE(first->result.ok());
  EXPECT_NE(first->result.reason.find("walled off"), std::string::npos) << first->result.reason;
  constexpr int kClouds = 31;
  for (int i = 0; i < kClouds; ++i) {
    CloudInput c;  // a small block somewhere else each time: the map changes
    c.points_m.emplace_back(10.0 + i, 5.0);
    c.observed_region_m = {{9.0 + i, 4.0}, {11.0 + i, 4.0}, {11.0 + i, 6.0}, {9.0 + i, 6.0}};
    for (int hit = 0; hit < 4; ++hit) worker->add_cloud(c);  // enough hits to mark it occupied
    worker->step();
  }
  // The first attempt, then after 1, 2, 4, 8 and 16 more changes.
  EXPECT_EQ(worker->stats().plans, 6u);
  EXPECT_EQ(worker->stats().failed_plans, 6u);
}

}  // namespace
}  // namespace tandem::usv
