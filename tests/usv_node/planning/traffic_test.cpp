// The planner against where other vessels will be: the keep-out grows with
// the time ahead, a start inside one is an escape, and the search keeps the
// hull out of a vessel coming head-on down its route at every time of the
// trajectory, where a plan on the map alone sails into it.
#include "usv_node/planning/traffic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "shared/core/otter_model.hpp"
#include "tests/usv_node/planning/planning_test_support.hpp"
#include "usv_node/planning/path_planner.hpp"

namespace tandem::usv {
namespace {

constexpr double kHullRadiusM = 1.54;  // the default footprint's inflation radius

PredictedVessel oncoming(double x_m, double y_m, double vx_mps) {
  PredictedVessel v;
  v.id = 7;
  v.position_m = Eigen::Vector2d(x_m, y_m);
  v.velocity_mps = Eigen::Vector2d(vx_mps, 0.0);
  v.radius_m = 0.5 * std::hypot(10.0, 4.0);
  v.position_sigma_m = 0.5;
  v.velocity_sigma_mps = 0.2;
  return v;
}

TEST(Traffic, TheKeepOutGrowsWithTheTimeAheadAndEndsAtTheHorizon) {
  TrafficConfig config;
  Traffic traffic(config, kHullRadiusM);
  traffic.set({oncoming(50.0, 0.0, -2.0)});
  const PredictedVessel& v = traffic.vessels()[0];
  EXPECT_NEAR(traffic.keep_out_m(v, 0.0), v.radius_m + kHullRadiusM + config.margin_m + 0.5, 1e-12);
  EXPECT_NEAR(traffic.keep_out_m(v, 10.0) - traffic.keep_out_m(v, 0.0), config.sigmas * 0.2 * 10.0, 1e-12);
  // The uncertainty's share is capped (0.5 + 0.2 t reaches 4 m at 17.5 s).
  EXPECT_NEAR(traffic.keep_out_m(v, 30.0), v.radius_m + kHullRadiusM + config.margin_m + config.max_uncertainty_m,
              1e-12);
  // Where it will be, not where it is: at 10 s it is at x = 30.
  EXPECT_LT(traffic.margin_m(Eigen::Vector2d(30.0, 0.0), 10.0), 0.0);
  EXPECT_GT(traffic.margin_m(Eigen::Vector2d(50.0, 0.0), 10.0), 0.0);
  // Beyond the horizon nothing is checked.
  EXPECT_TRUE(std::isinf(traffic.margin_m(Eigen::Vector2d(50.0 - 2.0 * 45.0, 0.0), 45.0)));
}

TEST(Traffic, AMotionIsCheckedAtTheTimeTheHullGetsThere) {
  Traffic traffic(TrafficConfig{}, kHullRadiusM);
  traffic.set({oncoming(40.0, 0.0, -2.0)});
  PathSegment ahead;
  ahead.start = {0.0, 0.0, 0.0};
  ahead.length_m = 20.0;
  ahead.speed_mps = 2.0;
  double end_s = 0.0;
  // 0-10 s along x = 0..20 while the vessel comes from 40 to 20: they meet.
  EXPECT_FALSE(traffic.segment_clear(ahead, 0.0, 2.0, &end_s));
  EXPECT_NEAR(end_s, 10.0, 1e-12);
  // The same motion 15 s later: the vessel is at x = 10 as it starts.
  EXPECT_FALSE(traffic.segment_clear(ahead, 15.0, 2.0));
  // 30 s later it has passed (x = -20 .. -40 while the hull sails 0 .. 20).
  EXPECT_TRUE(traffic.segment_clear(ahead, 30.0, 2.0));
  // Sideways, 20 m off its line: clear.
  PathSegment aside = ahead;
  aside.start = {0.0, 20.0, 0.0};
  EXPECT_TRUE(traffic.segment_clear(aside, 0.0, 2.0));
}

TEST(Traffic, AStartInsideAKeepOutMayOnlyGetFurtherOut) {
  Traffic traffic(TrafficConfig{}, kHullRadiusM);
  PredictedVessel still = oncoming(5.0, 0.0, 0.0);
  still.velocity_sigma_mps = 0.0;
  traffic.set({still});
  ASSERT_LT(traffic.margin_m(Eigen::Vector2d(0.0, 0.0), 0.0), 0.0);
  PathSegment away;
  away.start = {0.0, 0.0, kPi};  // heading south, away from it
  away.length_m = 6.0;
  away.speed_mps = 1.0;
  EXPECT_TRUE(traffic.segment_clear(away, 0.0, 1.0));
  PathSegment towards = away;
  towards.start.psi_rad = 0.0;
  EXPECT_FALSE(traffic.segment_clear(towards, 0.0, 1.0));
}

// Encounters from the own vessel heading north (+x) at 1.9 m/s at the
// origin: relative bearing and course, thresholds of TrafficConfig.
TEST(Traffic, EncountersAreClassifiedByBearingCourseAndSpeed) {
  Traffic traffic(TrafficConfig{}, kHullRadiusM);
  const auto vessel = [](double x, double y, double vx, double vy) {
    PredictedVessel v;
    v.position_m = Eigen::Vector2d(x, y);
    v.velocity_mps = Eigen::Vector2d(vx, vy);
    return v;
  };
  traffic.set({
      vessel(60.0, 2.0, -2.0, 0.1),   // dead ahead, reciprocal course
      vessel(40.0, 40.0, 0.0, -2.0),  // on the starboard bow, crossing westwards
      vessel(40.0, -40.0, 0.0, 2.0),  // on the port bow, crossing eastwards
      vessel(20.0, 1.0, 1.0, 0.0),    // ahead, same course, slower: overtaken by the own vessel
      vessel(-20.0, -1.0, 3.0, 0.0),  // astern, same course, faster: it overtakes
      vessel(30.0, 30.0, 0.1, 0.0),   // not under way
      vessel(60.0, 20.0, -2.0, 0.0),  // reciprocal course, 18 deg to starboard: not head-on
      // No risk of collision (Rule 7), no encounter: beside on a parallel
      // course at the same speed, drawing away, passing 40 m off.
      vessel(5.0, -10.0, 1.9, 0.0),
      vessel(-30.0, 30.0, -1.0, 1.0),
      vessel(60.0, 40.0, -2.0, 0.0),
  });
  traffic.classify(Pose2{0.0, 0.0, 0.0}, 1.9);
  const std::vector<Encounter> expected = {
      Encounter::kHeadOn, Encounter::kGiveWay, Encounter::kStandOn, Encounter::kOvertaking, Encounter::kOvertaken,
      Encounter::kNone,   Encounter::kGiveWay, Encounter::kNone,    Encounter::kNone,       Encounter::kNone};
  ASSERT_EQ(traffic.vessels().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(traffic.vessels()[i].encounter, expected[i])
        << i << ": " << to_string(traffic.vessels()[i].encounter) << ", expected " << to_string(expected[i]);
  }
}

class TrafficPlanning : public ::testing::Test {};

// The smallest distance, over the trajectory's samples, between the hull and
// the vessel where it is at the sample's time.
double closest_approach_m(const Trajectory& trajectory, const PredictedVessel& v, double* side_m = nullptr) {
  double closest = std::numeric_limits<double>::infinity();
  for (const TrajectoryPoint& p : trajectory) {
    const Eigen::Vector2d at = v.position_m + p.t_s * v.velocity_mps;
    const double d = std::hypot(p.x_m - at.x(), p.y_m - at.y());
    if (d < closest && side_m) *side_m = p.y_m - at.y();
    closest = std::min(closest, d);
  }
  return closest;
}

TEST_F(TrafficPlanning, AVesselHeadOnDownTheRouteIsKeptOutOfWhereItWillBe) {
  test::OpenWater water;
  PathPlanner planner(water.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request;
  request.start = {20.0, 50.0, 0.0};
  request.start_speed_mps = 1.9;
  request.goal.pose = {180.0, 50.0, 0.0};
  const PredictedVessel vessel = oncoming(110.0, 50.0, -2.0);

  const PlanResult blind = planner.plan(request);
  ASSERT_TRUE(blind.ok()) << blind.reason;
  request.vessels = {vessel};
  const PlanResult seen = planner.plan(request);
  ASSERT_TRUE(seen.ok()) << seen.reason;
  const double blind_cpa = closest_approach_m(blind.trajectory, vessel);
  double side_m = 0.0;  // east of the vessel (+y) is the own vessel's starboard, heading north
  const double seen_cpa = closest_approach_m(seen.trajectory, vessel, &side_m);
  std::printf(
      "closest approach to the oncoming vessel: %.2f m on the map alone, %.2f m with its prediction, %.2f m to the "
      "east (%s)\n",
      blind_cpa, seen_cpa, side_m, seen.reason.c_str());
  EXPECT_LT(blind_cpa, vessel.radius_m) << "the plan on the map alone sails into it";
  // The keep-out at the time of the closest approach (about 23 s ahead),
  // less what the trajectory's acceleration and turns shift in time.
  EXPECT_GT(seen_cpa, vessel.radius_m + kHullRadiusM + 0.5 * TrafficConfig{}.margin_m);
  // Rule 14: to starboard, passing port to port.
  EXPECT_GT(side_m, 0.0) << "passed on the vessel's starboard side";
}

// Seen late (23 m ahead, closing at 3.9 m/s), a head-on vessel leaves no
// path that keeps the margin from it: the planner gives way with the margin
// spent, clear of its keep-out without it, rather than failing (and the
// hull stopping on its track).
TEST_F(TrafficPlanning, AVesselSeenLateIsGivenWayToWithTheMarginSpent) {
  test::OpenWater water;
  PathPlanner planner(water.field, core::OtterModel(), PlannerConfig{});
  PlanRequest request;
  request.start = {20.0, 50.0, 0.0};
  request.start_speed_mps = 1.9;
  request.goal.pose = {180.0, 50.0, 0.0};
  const PredictedVessel vessel = oncoming(43.0, 50.0, -2.0);
  request.vessels = {vessel};
  const PlanResult plan = planner.plan(request);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_TRUE(plan.traffic_margin_spent) << plan.reason;
  const double cpa = closest_approach_m(plan.trajectory, vessel);
  std::printf("closest approach %.2f m (%s)\n", cpa, plan.reason.c_str());
  EXPECT_GT(cpa, vessel.radius_m + kHullRadiusM);

  // It does not keep the margin (none that does was found).
  Traffic traffic(PlannerConfig{}.traffic, kHullRadiusM);
  traffic.set({vessel});
  EXPECT_FALSE(traffic.path_clear(plan.path, 0.0, 1.9)) << "the plan does not keep the margin";
}

// Rule 15: a vessel crossing from the own starboard side is given way to,
// and passed astern of, never across its bow. Returns how far astern of it
// (along its course) the own track crosses its track; NaN if it does not.
// The plan in open water from (20, 50) heading north at 1.9 m/s to
// (180, 50) against one vessel 10 x 4 m, with the rules' cost at `rules_weight`.
PlanResult plan_against(const PredictedVessel& vessel, double rules_weight) {
  test::OpenWater water;
  PlannerConfig config;
  config.traffic.rules_weight = rules_weight;
  PathPlanner planner(water.field, core::OtterModel(), config);
  PlanRequest request;
  request.start = {20.0, 50.0, 0.0};
  request.start_speed_mps = 1.9;
  request.goal.pose = {180.0, 50.0, 0.0};
  request.vessels = {vessel};
  PlanResult plan = planner.plan(request);
  EXPECT_TRUE(plan.ok()) << plan.reason;
  return plan;
}

double astern_where_the_tracks_cross_m(double rules_weight, double* closest_m) {
  PredictedVessel vessel;
  vessel.position_m = Eigen::Vector2d(70.0, 120.0);  // east of the route, heading west across it
  vessel.velocity_mps = Eigen::Vector2d(0.0, -2.0);
  vessel.radius_m = 0.5 * std::hypot(10.0, 4.0);
  vessel.position_sigma_m = 0.5;
  vessel.velocity_sigma_mps = 0.2;
  const PlanResult plan = plan_against(vessel, rules_weight);
  *closest_m = closest_approach_m(plan.trajectory, vessel);
  for (std::size_t i = 1; i < plan.trajectory.size(); ++i) {
    const TrajectoryPoint& a = plan.trajectory[i - 1];
    const TrajectoryPoint& b = plan.trajectory[i];
    if (a.x_m < 70.0 && b.x_m >= 70.0) return b.y_m - (vessel.position_m.y() + b.t_s * vessel.velocity_mps.y());
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST_F(TrafficPlanning, AVesselCrossingFromStarboardIsPassedAstern) {
  double closest = 0.0, closest_without = 0.0;
  const double astern = astern_where_the_tracks_cross_m(TrafficConfig{}.rules_weight, &closest);
  const double without = astern_where_the_tracks_cross_m(0.0, &closest_without);
  std::printf("crossing its track %.1f m astern of it (without the rules' cost %.1f m); closest %.1f m (%.1f m)\n",
              astern, without, closest, closest_without);
  EXPECT_GT(astern, 0.0) << "crossed ahead of its bow";
  EXPECT_LT(without, 0.0) << "the keep-out alone crosses ahead here: the rules make the difference";
  EXPECT_GT(closest, 0.5 * std::hypot(10.0, 4.0) + kHullRadiusM);
}

// Rule 17(c): a vessel crossing from the own port side on a collision course
// gives way by the rules, but this one holds on, so the own vessel must act:
// not by turning to port for it. Returns the largest course change to port
// (deg, negative) while within 40 m of it.
double largest_turn_to_port_deg(double rules_weight) {
  PredictedVessel vessel;
  vessel.position_m = Eigen::Vector2d(80.0, 2.0);  // west of the route, heading east across it
  vessel.velocity_mps = Eigen::Vector2d(0.0, 1.5);
  vessel.radius_m = 0.5 * std::hypot(10.0, 4.0);
  const PlanResult plan = plan_against(vessel, rules_weight);
  double to_port = 0.0;
  for (const TrajectoryPoint& p : plan.trajectory) {
    const Eigen::Vector2d at = vessel.position_m + p.t_s * vessel.velocity_mps;
    if (std::hypot(p.x_m - at.x(), p.y_m - at.y()) < 40.0) to_port = std::min(to_port, p.psi_rad * 180.0 / kPi);
  }
  return to_port;
}

TEST_F(TrafficPlanning, AStandOnVesselThatMustActDoesNotTurnToPortForAVesselOnItsPortSide) {
  const double with_rules = largest_turn_to_port_deg(TrafficConfig{}.rules_weight);
  const double without = largest_turn_to_port_deg(0.0);
  std::printf("largest turn to port near it: %.1f deg (without the rules' cost %.1f deg)\n", with_rules, without);
  EXPECT_GT(with_rules, -TrafficConfig{}.stand_on_port_deg - 5.0) << "the trajectory may overshoot the path a little";
  EXPECT_LT(without, -TrafficConfig{}.stand_on_port_deg) << "the keep-out alone turns to port here";
}

// Rules 8(e) and 16: the give-way vessel may slacken its way instead of
// turning. A vessel crossing from starboard just beyond the end of a 10 m
// wide channel, at the time the own vessel would come out of it: there is
// no room to turn away in the channel, slowing down lets the vessel pass.
// The search chooses (the slow-ahead motion costs its time); without it
// the plan pivots or waits otherwise, and takes longer.
PlanResult plan_through_the_entrance(double slow_ahead_speed_mps, const PredictedVessel& vessel) {
  test::OpenWater water;
  water.add_box(25.0, 62.0, 0.0, 45.0);
  water.add_box(25.0, 62.0, 55.0, 100.0);
  PlannerConfig config;
  config.planning_speed_mps = 1.9;
  config.lattice.slow_ahead_speed_mps = slow_ahead_speed_mps;
  config.time_budget_s = 10.0;  // the choice is tested here, not the speed (a loaded machine is slow)
  PathPlanner planner(water.field, core::OtterModel(), config);
  PlanRequest request;
  request.start = {20.0, 50.0, 0.0};
  request.start_speed_mps = 1.9;
  request.goal.pose = {110.0, 50.0, 0.0};
  request.goal.heading_free = true;
  request.vessels = {vessel};
  return planner.plan(request);
}

TEST_F(TrafficPlanning, AGiveWayVesselSlowsDownAndLetsAVesselPassWhereTurningIsWorse) {
  PredictedVessel vessel;
  vessel.position_m = Eigen::Vector2d(72.0, 90.0);  // inside the entrance, heading west across the route
  vessel.velocity_mps = Eigen::Vector2d(0.0, -1.5);
  vessel.radius_m = 0.5 * std::hypot(10.0, 4.0);
  const PlanResult slows = plan_through_the_entrance(PlannerConfig{}.lattice.slow_ahead_speed_mps, vessel);
  const PlanResult turns = plan_through_the_entrance(0.0, vessel);
  ASSERT_TRUE(slows.ok()) << slows.reason;
  ASSERT_TRUE(turns.ok()) << turns.reason;
  double slowest = 1e9;
  for (const TrajectoryPoint& p : slows.trajectory) {
    if (p.x_m < 60.0) slowest = std::min(slowest, std::hypot(p.u_mps, p.v_mps));
  }
  const double cpa = closest_approach_m(slows.trajectory, vessel);
  std::printf(
      "slowing: %.1f m slow ahead, slowest %.2f m/s before the entrance, %.1f s, %.1f m, closest %.1f m (%s)\n"
      "without slow ahead: %.1f s, %.1f m (%s)\n",
      slows.path.length_of(Manoeuvre::kSlowAhead), slowest, slows.trajectory.back().t_s, slows.path.length_m(), cpa,
      slows.reason.c_str(), turns.trajectory.back().t_s, turns.path.length_m(), turns.reason.c_str());
  EXPECT_GT(slows.path.length_of(Manoeuvre::kSlowAhead), 0.0) << slows.reason;
  EXPECT_LT(slowest, 1.0);
  EXPECT_GT(cpa, vessel.radius_m + kHullRadiusM);
  EXPECT_LT(slows.trajectory.back().t_s, turns.trajectory.back().t_s) << "slowing down is the quicker way here";
}

}  // namespace
}  // namespace tandem::usv
