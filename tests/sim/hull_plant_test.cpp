#include "sim/hull_plant.hpp"

#include <gtest/gtest.h>

namespace tandem::sim {
namespace {

TEST(HullPlant, IntegratesTheSharedModelAtItsInternalStep) {
  const core::OtterModel model;
  HullPlantConfig config;
  config.internal_step_s = 0.01;
  HullPlant plant(model, config);
  const core::HullControl tau(124.7, 0.0);
  plant.command(tau, 1e9);
  plant.advance(2.0);
  core::HullState x = core::HullState::Zero();
  for (int i = 0; i < 200; ++i) x = model.step(x, tau, 0.01);
  EXPECT_NEAR(plant.time_s(), 2.0, 1e-9);
  EXPECT_LT((plant.state() - x).norm(), 1e-9);
  // Calls that are not multiples of the step lose no time.
  for (int i = 0; i < 10; ++i) plant.advance(0.015);
  EXPECT_NEAR(plant.time_s(), 2.15, 0.01);
}

TEST(HullPlant, SaturatesCommandsToThePropellerLimits) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{});
  plant.command(core::HullControl(1000.0, 0.0), 1e9);
  plant.advance(0.1);
  EXPECT_NEAR(plant.applied()[0], 2.0 * model.max_thrust_n(), 1e-6);
}

TEST(HullPlant, WatchdogZeroesThrustWhenCommandsStop) {
  const core::OtterModel model;
  HullPlant plant(model, HullPlantConfig{});
  plant.command(core::HullControl(100.0, 10.0), 0.5);
  plant.advance(0.4);
  EXPECT_EQ(plant.applied()[0], 100.0);
  plant.advance(0.3);
  EXPECT_EQ(plant.applied()[0], 0.0);
  EXPECT_EQ(plant.applied()[1], 0.0);
  EXPECT_EQ(plant.watchdog_trips(), 1u);
}

}  // namespace
}  // namespace tandem::sim
