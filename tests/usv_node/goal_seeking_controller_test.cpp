#include "usv_node/goal_seeking_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::usv {
namespace {

// Closed loop on the hull model: from rest, facing away, the vessel reaches a
// goal behind it and to the side, and stops commanding thrust there.
TEST(GoalSeekingController, ReachesAGoalBehindTheVessel) {
  const core::OtterModel model;
  const GoalSeekingController controller(model, GoalSeekingConfig{});
  GoalSeekingTarget target;
  target.x_m = -30.0;
  target.y_m = 20.0;
  core::HullState x = core::HullState::Zero();
  double t = 0.0;
  for (; t < 120.0 && !GoalSeekingController::arrived(x, target); t += 0.1) {
    const core::HullControl tau = controller.command(x, target);
    const auto thrusts = model.thrusts_from_tau(tau);
    ASSERT_LE(thrusts.port_n, model.max_thrust_n() + 1e-9);
    ASSERT_GE(thrusts.starboard_n, model.min_thrust_n() - 1e-9);
    for (int i = 0; i < 10; ++i) x = model.step(x, tau, 0.01);
  }
  EXPECT_TRUE(GoalSeekingController::arrived(x, target)) << x.transpose();
  EXPECT_LT(t, 60.0);
  EXPECT_EQ(controller.command(x, target), core::HullControl::Zero());
}

TEST(GoalSeekingController, TurnsTowardsAGoalToStarboard) {
  const core::OtterModel model;
  const GoalSeekingController controller(model, GoalSeekingConfig{});
  GoalSeekingTarget target;
  target.x_m = 10.0;
  target.y_m = 10.0;  // east of north: starboard, positive yaw moment
  const core::HullControl tau = controller.command(core::HullState::Zero(), target);
  EXPECT_GT(tau[1], 0.0);
}

}  // namespace
}  // namespace tandem::usv
