#include "usv_node/planning/hull_turning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace tandem::usv {
namespace {

constexpr double kRadToDeg = 180.0 / kPi;

core::HullControl tau_of(const core::OtterModel& model, double n_port, double n_starboard) {
  return model.tau_from_thrusts(
      {model.thrust_from_propeller_speed(n_port), model.thrust_from_propeller_speed(n_starboard)});
}

TEST(HullTurning, TurningRadiusAtThePlanningSpeedIsTheHullsOwn) {
  const core::OtterModel model;
  const SteadyMotion turn = tightest_steady_turn(model, 1.6, TurnDerivationConfig{});
  std::cout << "[ turning ] tightest steady turn at 1.6 m/s: R = " << turn.radius_m()
            << " m, r = " << turn.yaw_rate_radps * kRadToDeg << " deg/s, tau_u = " << turn.tau_u_n
            << " N, tau_r = " << turn.tau_r_nm << " N m, sideslip = " << turn.sideslip_rad() * kRadToDeg << " deg\n";
  RecordProperty("turning_radius_at_1_6_mps_m", std::to_string(turn.radius_m()));
  EXPECT_NEAR(turn.speed_mps(), 1.6, 1e-3);
  EXPECT_GT(turn.radius_m(), 5.0);  // docs/hull_model.md: about 5-9 m at 1.5-2.3 m/s
  EXPECT_LT(turn.radius_m(), 9.0);
  EXPECT_GT(turn.yaw_rate_radps, 0.0);  // starboard
  // The yaw moment is the largest the propellers allow at that surge force.
  EXPECT_NEAR(turn.tau_r_nm, max_yaw_moment_nm(model, turn.tau_u_n), 1e-9);
}

TEST(HullTurning, RadiusGrowsWithSpeedAndMatchesTheReferenceRange) {
  const core::OtterModel model;
  const TurnDerivationConfig config;
  double last = 0.0;
  for (double speed : {1.5, 1.7, 2.0, 2.3}) {
    const double r = tightest_steady_turn(model, speed, config).radius_m();
    EXPECT_GT(r, last);
    EXPECT_GT(r, 4.5);
    EXPECT_LT(r, 9.0);
    last = r;
  }
}

TEST(HullTurning, SmallerYawMomentFractionGivesWiderTurns) {
  const core::OtterModel model;
  TurnDerivationConfig config;
  const double full = tightest_steady_turn(model, 1.6, config).radius_m();
  config.yaw_moment_fraction = 0.8;
  const double reduced = tightest_steady_turn(model, 1.6, config).radius_m();
  EXPECT_GT(reduced, full * 1.05);
}

// docs/hull_model.md, "The reference table the tests check": the simulation reproduces it.
TEST(HullTurning, SimulationReproducesTheReferenceTable) {
  const core::OtterModel model;
  const TurnDerivationConfig config;
  struct Row {
    double n_port, n_starboard, speed_mps, yaw_rate_degps, radius_m;
  };
  for (const Row& row :
       {Row{103.9, 80.0, 2.34, 15.6, 8.6}, Row{103.9, 0.0, 1.46, 17.3, 4.9}, Row{103.9, -101.7, 0.64, 20.0, 1.9}}) {
    const SteadyMotion m = simulate_steady_motion(model, tau_of(model, row.n_port, row.n_starboard), config);
    EXPECT_NEAR(m.speed_mps(), row.speed_mps, 0.02);
    EXPECT_NEAR(m.yaw_rate_radps * kRadToDeg, row.yaw_rate_degps, 0.15);
    EXPECT_NEAR(m.radius_m(), row.radius_m, 0.1);
  }
}

TEST(HullTurning, MaxYawMomentRespectsThePropellerLimits) {
  const core::OtterModel model;
  for (double tau_u : {0.0, 50.0, 124.0, 200.0, 239.0}) {
    const double tau_r = max_yaw_moment_nm(model, tau_u);
    const core::PropellerThrusts t = model.thrusts_from_tau(core::HullControl(tau_u, tau_r));
    EXPECT_LE(t.port_n, model.max_thrust_n() + 1e-9);
    EXPECT_GE(t.starboard_n, model.min_thrust_n() - 1e-9);
    EXPECT_GE(tau_r, 0.0);
  }
  EXPECT_NEAR(max_yaw_moment_nm(model, 2.0 * model.max_thrust_n()), 0.0, 1e-9);
}

TEST(HullTurning, SteadyStateSolverAgreesWithTheSimulation) {
  const core::OtterModel model;
  const SteadyMotion simulated = tightest_steady_turn(model, 1.6, TurnDerivationConfig{});
  const SteadyStateSolver solver(model, 0.6, 60);
  const SteadyMotion solved = solver.solve(1.6, 1.0 / simulated.radius_m(), Direction::kForward);
  EXPECT_NEAR(solved.surge_mps, simulated.surge_mps, 1e-3);
  EXPECT_NEAR(solved.sway_mps, simulated.sway_mps, 1e-3);
  EXPECT_NEAR(solved.yaw_rate_radps, simulated.yaw_rate_radps, 1e-3);
  EXPECT_NEAR(solved.tau_u_n, simulated.tau_u_n, 0.1);
  EXPECT_NEAR(solved.tau_r_nm, simulated.tau_r_nm, 0.1);
  // A straight line needs the straight-line surge force and no yaw moment,
  // and a port turn mirrors a starboard one.
  const SteadyMotion straight = solver.solve(1.607, 0.0, Direction::kForward);
  EXPECT_NEAR(straight.tau_u_n, 124.7, 0.5);  // reference: n = 75 rad/s both
  EXPECT_NEAR(straight.tau_r_nm, 0.0, 1e-6);
  const SteadyMotion port = solver.solve(1.6, -1.0 / simulated.radius_m(), Direction::kForward);
  EXPECT_NEAR(port.sway_mps, -solved.sway_mps, 1e-6);
  EXPECT_NEAR(port.tau_r_nm, -solved.tau_r_nm, 1e-6);
}

TEST(HullTurning, UnreachableSpeedIsAnError) {
  const core::OtterModel model;
  EXPECT_THROW(tightest_steady_turn(model, 3.5, TurnDerivationConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::usv
