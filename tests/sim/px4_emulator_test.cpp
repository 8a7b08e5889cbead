// The emulated PX4's mode logic: offboard only with its heartbeat, the
// setpoint flown in the world frame, and the hold when the heartbeat stops.
#include "sim/px4_emulator.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tandem::sim {
namespace {

dds::px4::OffboardControlMode_ position_heartbeat() {
  dds::px4::OffboardControlMode_ h;
  h.position(true);
  return h;
}

dds::px4::VehicleCommand_ set_offboard() {
  dds::px4::VehicleCommand_ c;
  c.command(176);
  c.param1(1.0f);
  c.param2(6.0f);
  return c;
}

dds::px4::TrajectorySetpoint_ setpoint_at(float n, float e, float d) {
  dds::px4::TrajectorySetpoint_ s;
  s.position() = {n, e, d};
  s.velocity() = {0.5f, 0.0f, 0.0f};
  s.yaw(0.25f);
  return s;
}

Px4EmulatorConfig config_with_origin() {
  Px4EmulatorConfig c;
  c.local_origin_in_world_m = Eigen::Vector3d(10.0, 20.0, 0.0);
  c.offboard_loss_timeout_s = 1.0;
  return c;
}

TEST(Px4ModeLogic, HoversInPositionModeUntilOffboardIsGranted) {
  Px4ModeLogic logic(config_with_origin());
  EXPECT_TRUE(logic.armed());
  EXPECT_EQ(logic.nav_state(), 2);
  const UavSetpointCommand hold = logic.step(0.0, Eigen::Vector3d(1.0, 2.0, -30.0), 0.1);
  EXPECT_TRUE(hold.position_ned_m.isApprox(Eigen::Vector3d(1.0, 2.0, -30.0)));
  // It stays where the hold began, wherever the vehicle drifts.
  EXPECT_TRUE(logic.step(0.5, Eigen::Vector3d(1.5, 2.0, -30.0), 0.1).position_ned_m.isApprox(hold.position_ned_m));
  // A setpoint alone does not make it follow.
  logic.on_setpoint(0.6, setpoint_at(5.0f, 5.0f, -25.0f));
  EXPECT_TRUE(logic.step(0.7, Eigen::Vector3d(1.5, 2.0, -30.0), 0.1).position_ned_m.isApprox(hold.position_ned_m));
}

TEST(Px4ModeLogic, RefusesOffboardWithoutTheHeartbeat) {
  Px4ModeLogic logic(config_with_origin());
  logic.on_setpoint(0.0, setpoint_at(5.0f, 5.0f, -25.0f));
  EXPECT_FALSE(logic.on_command(0.1, set_offboard()));
  // A heartbeat that does not ask for position control is not enough either.
  logic.on_heartbeat(0.2, dds::px4::OffboardControlMode_());
  EXPECT_FALSE(logic.on_command(0.2, set_offboard()));
  EXPECT_EQ(logic.nav_state(), 2);
  EXPECT_EQ(logic.commands_denied(), 2u);
}

TEST(Px4ModeLogic, InOffboardFliesTheSetpointInTheWorldAndHoldsWhenTheHeartbeatStops) {
  Px4ModeLogic logic(config_with_origin());
  logic.on_heartbeat(0.0, position_heartbeat());
  logic.on_setpoint(0.0, setpoint_at(5.0f, -5.0f, -25.0f));
  ASSERT_TRUE(logic.on_command(0.05, set_offboard()));
  EXPECT_EQ(logic.nav_state(), 14);
  const UavSetpointCommand c = logic.step(0.1, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_TRUE(c.position_ned_m.isApprox(Eigen::Vector3d(15.0, 15.0, -25.0)));  // local + origin
  EXPECT_TRUE(c.velocity_ff_ned_mps.isApprox(Eigen::Vector3d(0.5, 0.0, 0.0)));
  EXPECT_FLOAT_EQ(static_cast<float>(c.yaw_rad), 0.25f);
  // Heartbeats keep it in offboard ...
  logic.on_heartbeat(0.9, position_heartbeat());
  EXPECT_EQ(logic.step(1.5, Eigen::Vector3d::Zero(), 0.0).position_ned_m(0), 15.0);
  // ... their loss for longer than the timeout puts it in hold where it is.
  const UavSetpointCommand hold = logic.step(2.0, Eigen::Vector3d(14.0, 14.0, -26.0), 0.2);
  EXPECT_EQ(logic.nav_state(), 4);
  EXPECT_EQ(logic.offboard_losses(), 1u);
  EXPECT_TRUE(hold.position_ned_m.isApprox(Eigen::Vector3d(14.0, 14.0, -26.0)));
  // A heartbeat alone does not bring offboard back: it must be asked for.
  logic.on_heartbeat(2.5, position_heartbeat());
  EXPECT_EQ(logic.step(2.6, Eigen::Vector3d(14.0, 14.0, -26.0), 0.2).position_ned_m(0), 14.0);
  EXPECT_EQ(logic.nav_state(), 4);
  ASSERT_TRUE(logic.on_command(2.6, set_offboard()));
  EXPECT_EQ(logic.step(2.7, Eigen::Vector3d(14.0, 14.0, -26.0), 0.2).position_ned_m(0), 15.0);
}

TEST(Px4ModeLogic, AnOffboardSetpointWithoutPositionHolds) {
  Px4ModeLogic logic(config_with_origin());
  logic.on_heartbeat(0.0, position_heartbeat());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  logic.on_setpoint(0.0, setpoint_at(nan, nan, nan));
  ASSERT_TRUE(logic.on_command(0.0, set_offboard()));
  EXPECT_TRUE(
      logic.step(0.1, Eigen::Vector3d(3.0, 4.0, -30.0), 0.0).position_ned_m.isApprox(Eigen::Vector3d(3.0, 4.0, -30.0)));
}

}  // namespace
}  // namespace tandem::sim
