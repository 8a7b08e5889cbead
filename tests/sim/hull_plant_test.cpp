#include "sim/hull_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::sim {
namespace {

core::HullControl tau_for_speeds(const core::OtterModel& m, double n_port, double n_stbd) {
  return m.tau_from_thrusts({m.thrust_from_propeller_speed(n_port), m.thrust_from_propeller_speed(n_stbd)});
}

// Behind the propeller dynamics the plant settles where the bare model does:
// the reference steady state at 75 / 75 rad/s (1.607 m/s) and in the 8.6 m turn.
TEST(HullPlant, ReachesTheReferenceSteadyStates) {
  const core::OtterModel model;
  {
    HullPlant plant(model, HullPlantConfig{});
    plant.command(tau_for_speeds(model, 75.0, 75.0), 1e9);
    plant.advance(60.0);
    EXPECT_NEAR(plant.state()(3), 1.607, 0.02 * 1.607);
    EXPECT_NEAR(plant.n_port_radps(), 75.0, 1e-6);
  }
  {
    HullPlant plant(model, HullPlantConfig{});
    plant.command(tau_for_speeds(model, 103.9, 80.0), 1e9);
    plant.advance(120.0);
    const auto& x = plant.state();
    const double radius = std::hypot(x(3), x(4)) / x(5);
    EXPECT_NEAR(x(3), 2.34, 0.02 * 2.34);
    EXPECT_NEAR(radius, 8.6, 0.05 * 8.6);
  }
}

TEST(HullPlant, PropellersFollowTheirCommandWithTheTimeConstant) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{});
  plant.command(tau_for_speeds(model, 80.0, 80.0), 1e9);
  plant.advance(model.params().propeller_time_constant_s);
  // First order: 1 - 1/e of the step after one time constant.
  EXPECT_NEAR(plant.n_port_radps(), 80.0 * (1.0 - std::exp(-1.0)), 0.01 * 80.0);
  plant.advance(1.0);
  EXPECT_NEAR(plant.n_port_radps(), 80.0, 0.01);
}

TEST(HullPlant, EachPropellerSaturatesAtItsLimit) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{});
  plant.command(core::HullControl(1000.0, 0.0), 1e9);
  plant.advance(2.0);
  EXPECT_NEAR(plant.thrusts().port_n, model.max_thrust_n(), 1e-6);
  EXPECT_NEAR(plant.applied()(0), 2.0 * model.max_thrust_n(), 1e-6);
  plant.command(core::HullControl(0.0, -1000.0), 1e9);  // hard to port
  plant.advance(2.0);
  EXPECT_NEAR(plant.thrusts().port_n, model.min_thrust_n(), 1e-6);
  EXPECT_NEAR(plant.thrusts().starboard_n, model.max_thrust_n(), 1e-6);
}

TEST(HullPlant, WatchdogStopsThePropellersWhenCommandsStop) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{});
  plant.command(core::HullControl(100.0, 10.0), 0.5);
  plant.advance(0.45);
  EXPECT_GT(plant.n_port_radps(), 10.0);
  plant.advance(1.5);
  EXPECT_NEAR(plant.n_port_radps(), 0.0, 1e-3);
  EXPECT_NEAR(plant.applied().norm(), 0.0, 1e-3);
  EXPECT_EQ(plant.watchdog_trips(), 1u);
}

// Energy on a known manoeuvre: a straight run at the 75 / 75 rad/s steady
// state for 60 s draws 2 P(T, u) * 60 s, P from the actuator-disk formula.
TEST(HullPlant, EnergyIsPropellerPowerIntegratedOverTime) {
  const core::OtterModel model;
  HullPlantConfig config;
  config.initial_state(3) = 1.607;  // start at the steady speed
  HullPlant plant(model, config);
  const double thrust = model.thrust_from_propeller_speed(75.0);
  plant.command(tau_for_speeds(model, 75.0, 75.0), 1e9);
  plant.advance(5.0);  // propellers up to speed
  const double e0 = plant.energy_j();
  plant.advance(60.0);
  const double expected = 2.0 * propulsion_power_w(config.propulsion, thrust, 1.607) * 60.0;
  EXPECT_NEAR(plant.energy_j() - e0, expected, 0.01 * expected);

  // The formula itself: at rest, P = T^1.5 / sqrt(2 rho A) / eta.
  const double area = M_PI * 0.25 * config.propulsion.propeller_diameter_m * config.propulsion.propeller_diameter_m;
  EXPECT_NEAR(propulsion_power_w(config.propulsion, 100.0, 0.0),
              std::pow(100.0, 1.5) / std::sqrt(2.0 * 1025.0 * area) / config.propulsion.drive_efficiency, 1e-9);
  EXPECT_EQ(propulsion_power_w(config.propulsion, 0.0, 2.0), 0.0);

  HullPlant idle(model, HullPlantConfig{});
  idle.advance(10.0);
  EXPECT_EQ(idle.energy_j(), 0.0);
}

TEST(HullPlant, CurrentDriftsTheVesselAndWindAndWavesPushIt) {
  const core::OtterModel model;
  DisturbanceConfig d;
  d.current.mean_world_mps = Eigen::Vector2d(0.0, 0.3);
  HullPlant drifting(model, HullPlantConfig{}, d, 3);
  drifting.advance(60.0);
  // Without thrust the hull ends up moving with the water.
  EXPECT_NEAR(drifting.state()(1), 0.3 * 60.0, 1.5);
  EXPECT_NEAR(drifting.state()(0), 0.0, 0.5);

  DisturbanceConfig storm;
  storm.wind.mean_speed_mps = 10.0;
  storm.wind.towards_rad = M_PI / 2;  // towards east
  storm.waves.significant_height_m = 0.5;
  HullPlant pushed(model, HullPlantConfig{}, storm, 3);
  pushed.advance(30.0);
  EXPECT_GT(pushed.state()(1), 1.0);

  // Same seed, same disturbance: the same path.
  HullPlant again(model, HullPlantConfig{}, storm, 3);
  again.advance(30.0);
  EXPECT_EQ(again.state(), pushed.state());
}

}  // namespace
}  // namespace tandem::sim
