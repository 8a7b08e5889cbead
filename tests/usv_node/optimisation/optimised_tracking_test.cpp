// The paper's chain on every scenario: planner trajectory -> optimiser ->
// NMPC in closed loop with the simulator's plant (propeller dynamics, RK4 at
// 0.01 s, calm water), and the PID + line-of-sight baseline on the same
// optimised reference.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/usv_node/control/closed_loop.hpp"
#include "tests/usv_node/planning/planning_test_support.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/optimisation/trajectory_optimiser.hpp"

namespace tandem::usv {
namespace {

class OptimisedTracking : public ::testing::TestWithParam<const char*> {};

TEST_P(OptimisedTracking, NmpcTracksTheOptimisedTrajectoryAndBeatsPid) {
  const test::ScenarioMap map(GetParam());
  core::OtterModel model;
  const PlannerConfig planner_config;
  PathPlanner planner(map.field, model, planner_config);
  PlanRequest request = map.request();
  request.time_budget_s = 2.0;
  const PlanResult plan = planner.plan(request);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const Trajectory& x_ref = plan.trajectory;
  core::HullState x0 = test::reference_state(x_ref.front());
  OptimiserConfig oc;
  oc.max_time_s = 2.0;
  TrajectoryOptimiser optimiser(model, oc);
  const OptimiserResult opt = optimiser.optimise(x_ref, x0, &map.field, planner_config.footprint.inflation_radius_m());
  ASSERT_TRUE(opt.ok()) << opt.reason;
  const Trajectory& ref = opt.trajectory;

  NmpcTracker nmpc(model, NmpcConfig{});
  const test::ClosedLoopResult n =
      test::run_closed_loop(model, ref, [&](const core::HullState& x, double t) { return nmpc.step(x, t, ref).tau; });
  PidLosTracker pid(model, PidConfig{});
  const test::ClosedLoopResult p =
      test::run_closed_loop(model, ref, [&](const core::HullState& x, double t) { return pid.step(x, t, ref).tau; });
  std::printf("[%-16s] optimised %zu samples: NMPC rmse %.4f m max %.4f m | PID rmse %.4f m max %.4f m\n", GetParam(),
              ref.size(), n.rmse_m, n.max_error_m, p.rmse_m, p.max_error_m);
  EXPECT_TRUE(n.finite);
  EXPECT_LE(n.rmse_m, 0.05);
  EXPECT_TRUE(p.finite);
  EXPECT_LE(p.rmse_m, 0.5) << "the PID baseline works";
  EXPECT_GT(p.rmse_m, n.rmse_m) << "NMPC beats PID";
}

const char* const kScenarios[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                                  "narrow_channel", "harbour",    "crossing_vessels", "random"};
INSTANTIATE_TEST_SUITE_P(Scenarios, OptimisedTracking, ::testing::ValuesIn(kScenarios));

// Boxed in at the start (a wall 4 m ahead; the end of a bay 8 m wide), at
// usv_node's planning speed: the plan pivots or backs out, slowing down and
// speeding up again, and the optimiser and both trackers sail it.
class BoxedInTracking : public ::testing::TestWithParam<const char*> {};

TEST_P(BoxedInTracking, PivotsAndAsternAreOptimisedAndTracked) {
  const test::ScenarioMap map(GetParam());
  core::OtterModel model;
  PlannerConfig planner_config;
  planner_config.planning_speed_mps = 1.9;
  PathPlanner planner(map.field, model, planner_config);
  PlanRequest request = map.request();
  request.time_budget_s = 2.0;
  const PlanResult plan = planner.plan(request);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const double pivot = plan.path.length_of(Manoeuvre::kPivot);
  const double astern = plan.path.length_of(Manoeuvre::kAstern);
  const double slow = plan.path.length_of(Manoeuvre::kSlowTurn);
  ASSERT_GT(pivot + astern + slow, 0.0) << plan.reason;
  OptimiserConfig oc;
  oc.max_time_s = 2.0;
  TrajectoryOptimiser optimiser(model, oc);
  const OptimiserResult opt = optimiser.optimise(plan.trajectory, test::reference_state(plan.trajectory.front()),
                                                 &map.field, planner_config.footprint.inflation_radius_m());
  ASSERT_TRUE(opt.ok()) << opt.reason;
  const Trajectory& ref = opt.trajectory;
  double slowest = 1e9, fastest = 0.0;  // a speed change along the reference: down for the manoeuvre, up after
  for (const auto& p : ref) {
    if (p.t_s < 3.0 || p.t_s > ref.back().t_s - 10.0) continue;
    const double speed = std::hypot(p.u_mps, p.v_mps);
    slowest = std::min(slowest, speed);
    fastest = std::max(fastest, speed);
  }
  EXPECT_LT(slowest, 0.8);
  EXPECT_GT(fastest, 1.5);

  NmpcTracker nmpc(model, NmpcConfig{});
  const test::ClosedLoopResult n =
      test::run_closed_loop(model, ref, [&](const core::HullState& x, double t) { return nmpc.step(x, t, ref).tau; });
  PidLosTracker pid(model, PidConfig{});
  const test::ClosedLoopResult p =
      test::run_closed_loop(model, ref, [&](const core::HullState& x, double t) { return pid.step(x, t, ref).tau; });
  std::printf(
      "[%-10s] %.1f m pivot, %.1f m astern, %.1f m slow turn; speed %.2f .. %.2f m/s; NMPC rmse %.3f m max "
      "%.3f m | PID rmse %.3f m max %.3f m\n",
      GetParam(), pivot, astern, slow, slowest, fastest, n.rmse_m, n.max_error_m, p.rmse_m, p.max_error_m);
  EXPECT_TRUE(n.finite);
  EXPECT_LE(n.rmse_m, 0.1);
  EXPECT_LE(n.max_error_m, 0.5);
  EXPECT_TRUE(p.finite);
  EXPECT_LE(p.max_error_m, 1.5) << "the PID baseline sails it too";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BoxedInTracking, ::testing::Values("wall_ahead", "narrow_bay"));

}  // namespace
}  // namespace tandem::usv
