// The PX4 bridge's core: PX4's odometry into Tandem's world, Tandem's
// setpoints into PX4's frame, PX4's clock onto the bridge's, and the
// supervisor that decides when to stream and when to ask for offboard.
#include "bridges/px4/px4_offboard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tandem::bridge {
namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr std::int64_t kS = 1'000'000'000;

px4::VehicleOdometry_ level_odometry() {
  px4::VehicleOdometry_ o;
  o.timestamp(5'000'000);
  o.timestamp_sample(4'990'000);
  o.pose_frame(kPx4PoseFrameNed);
  o.velocity_frame(kPx4VelocityFrameNed);
  o.position() = {1.0f, 2.0f, -30.0f};
  o.q() = {1.0f, 0.0f, 0.0f, 0.0f};
  o.velocity() = {0.5f, -0.25f, 0.1f};
  o.angular_velocity() = {0.01f, 0.02f, 0.03f};
  return o;
}

TEST(Px4Odometry, IsShiftedIntoTandemsWorldWithItsConventionsKept) {
  const Eigen::Vector3d origin(100.0, -50.0, 0.5);
  UavOdometry out;
  ASSERT_EQ(odometry_to_world(level_odometry(), origin, out), nullptr);
  EXPECT_EQ(out.sample_us, 4'990'000u);
  EXPECT_TRUE(out.position_m.isApprox(Eigen::Vector3d(101.0, -48.0, -29.5), 1e-6));
  EXPECT_TRUE(out.velocity_mps.isApprox(Eigen::Vector3d(0.5, -0.25, 0.1), 1e-6));
  EXPECT_TRUE(out.angular_rate_radps.isApprox(Eigen::Vector3d(0.01, 0.02, 0.03), 1e-6));
  EXPECT_NEAR(out.q_world_body.w(), 1.0, 1e-9);
}

TEST(Px4Odometry, BodyFrameVelocityIsRotatedIntoNed) {
  px4::VehicleOdometry_ o = level_odometry();
  // Heading east (yaw +90 deg about down), moving forward at 2 m/s in the body frame.
  const Eigen::Quaterniond yaw_east(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  o.q() = {float(yaw_east.w()), float(yaw_east.x()), float(yaw_east.y()), float(yaw_east.z())};
  o.velocity_frame(kPx4VelocityFrameBodyFrd);
  o.velocity() = {2.0f, 0.0f, 0.0f};
  UavOdometry out;
  ASSERT_EQ(odometry_to_world(o, Eigen::Vector3d::Zero(), out), nullptr);
  EXPECT_NEAR(out.velocity_mps(0), 0.0, 1e-6);  // north
  EXPECT_NEAR(out.velocity_mps(1), 2.0, 1e-6);  // east
}

TEST(Px4Odometry, RefusesWhatCannotBePlacedInTheWorld) {
  UavOdometry out;
  px4::VehicleOdometry_ frd = level_odometry();
  frd.pose_frame(2);  // FRD: no heading reference, not north-aligned
  EXPECT_STREQ(odometry_to_world(frd, Eigen::Vector3d::Zero(), out), "pose_frame");
  px4::VehicleOdometry_ unknown_velocity = level_odometry();
  unknown_velocity.velocity_frame(0);
  EXPECT_STREQ(odometry_to_world(unknown_velocity, Eigen::Vector3d::Zero(), out), "velocity_frame");
  px4::VehicleOdometry_ no_position = level_odometry();
  no_position.position()[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_STREQ(odometry_to_world(no_position, Eigen::Vector3d::Zero(), out), "not_finite");
  px4::VehicleOdometry_ no_attitude = level_odometry();
  no_attitude.q()[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_STREQ(odometry_to_world(no_attitude, Eigen::Vector3d::Zero(), out), "not_finite");
  px4::VehicleOdometry_ zero_attitude = level_odometry();
  zero_attitude.q() = {0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_STREQ(odometry_to_world(zero_attitude, Eigen::Vector3d::Zero(), out), "not_finite");
  px4::VehicleOdometry_ infinite_rate = level_odometry();
  infinite_rate.angular_velocity()[2] = std::numeric_limits<float>::infinity();
  EXPECT_STREQ(odometry_to_world(infinite_rate, Eigen::Vector3d::Zero(), out), "not_finite");
}

TEST(Px4Setpoint, IsInPx4sLocalFrameWithWhatPx4ShouldNotControlLeftNaN) {
  const Eigen::Vector3d origin(100.0, -50.0, 0.5);
  const px4::TrajectorySetpoint_ s = trajectory_setpoint(Eigen::Vector3d(110.0, -40.0, -25.0),
                                                         Eigen::Vector3d(1.5, 0.0, -0.2), 3.5 * M_PI, origin, 123'456);
  EXPECT_EQ(s.timestamp(), 123'456u);
  EXPECT_FLOAT_EQ(s.position()[0], 10.0f);
  EXPECT_FLOAT_EQ(s.position()[1], 10.0f);
  EXPECT_FLOAT_EQ(s.position()[2], -25.5f);
  EXPECT_FLOAT_EQ(s.velocity()[0], 1.5f);
  EXPECT_FLOAT_EQ(s.velocity()[2], -0.2f);
  EXPECT_NEAR(s.yaw(), -0.5 * M_PI, 1e-6);  // wrapped into -pi .. pi
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(s.acceleration()[i]));
    EXPECT_TRUE(std::isnan(s.jerk()[i]));
  }
  EXPECT_TRUE(std::isnan(s.yawspeed()));
}

TEST(Px4Messages, HeartbeatAsksForPositionControlAndCommandsCarryTheirAddresses) {
  const px4::OffboardControlMode_ h = offboard_heartbeat(42);
  EXPECT_EQ(h.timestamp(), 42u);
  EXPECT_TRUE(h.position());
  EXPECT_FALSE(h.velocity() || h.acceleration() || h.attitude() || h.body_rate() || h.actuator());
  Px4Addresses a;
  a.target_system = 2;
  a.source_component = 191;
  const px4::VehicleCommand_ c = vehicle_command(kPx4CommandSetMode, 1.0f, kPx4CustomMainModeOffboard, 7, a);
  EXPECT_EQ(c.command(), 176u);
  EXPECT_FLOAT_EQ(c.param1(), 1.0f);
  EXPECT_FLOAT_EQ(c.param2(), 6.0f);
  EXPECT_EQ(c.target_system(), 2);
  EXPECT_EQ(c.source_component(), 191);
  EXPECT_TRUE(c.from_external());
}

TEST(Px4TimeMap, TakesTheFastestSampleAndFollowsARestart) {
  Px4TimeMap map(5.0);
  EXPECT_FALSE(map.valid());
  // PX4 booted 10 s before the bridge's time 1000 s; delays 30, 5, 12 ms.
  const std::int64_t t0 = 1000 * kS;
  map.observe(10'000'000, t0 + 30 * kMs);
  map.observe(10'100'000, t0 + 100 * kMs + 5 * kMs);
  map.observe(10'200'000, t0 + 200 * kMs + 12 * kMs);
  ASSERT_TRUE(map.valid());
  EXPECT_EQ(map.offset_ns(), t0 - 10 * kS + 5 * kMs);
  EXPECT_EQ(map.to_local_ns(10'300'000), t0 + 300 * kMs + 5 * kMs);
  EXPECT_EQ(map.to_px4_us(t0 + 305 * kMs), 10'300'000u);
  // The fast sample leaves the window after 5 s; the slower ones then count.
  map.observe(16'000'000, t0 + 6 * kS + 20 * kMs);
  EXPECT_EQ(map.offset_ns(), t0 - 10 * kS + 20 * kMs);
  // PX4 restarts: its clock starts again near 0.
  map.observe(2'000'000, t0 + 8 * kS);
  EXPECT_EQ(map.restarts(), 1u);
  EXPECT_EQ(map.to_local_ns(2'000'000), t0 + 8 * kS);
}

struct Clocked {
  OffboardSupervisor supervisor;
  std::int64_t now = 0;
  explicit Clocked(const OffboardConfig& c) : supervisor(c) {}
  // One stream period (50 ms) with fresh odometry and, if given, a setpoint and status.
  OffboardActions tick(bool setpoint_fresh, std::optional<std::uint8_t> nav_state, bool armed = true) {
    now += 50 * kMs;
    if (setpoint_fresh) last_setpoint = now;
    std::optional<Px4Status> status;
    if (nav_state) status = Px4Status{armed, *nav_state, now};
    return supervisor.step(now, last_setpoint, now, status);
  }
  std::optional<std::int64_t> last_setpoint;
};

TEST(OffboardSupervisor, StreamsOnlyWithPx4AndFreshSetpoints) {
  OffboardConfig c;
  OffboardSupervisor s(c);
  EXPECT_FALSE(s.step(1 * kS, 1 * kS, std::nullopt, std::nullopt).stream);
  EXPECT_EQ(s.state(), OffboardState::kNoPx4);
  EXPECT_FALSE(s.step(2 * kS, std::nullopt, 2 * kS, std::nullopt).stream);
  EXPECT_EQ(s.state(), OffboardState::kWaitingForSetpoints);
  EXPECT_TRUE(s.step(3 * kS, 3 * kS, 3 * kS, std::nullopt).stream);
  EXPECT_EQ(s.state(), OffboardState::kStreaming);
  // The setpoint ages past setpoint_timeout_s: the stream stops.
  EXPECT_FALSE(s.step(3 * kS + 600 * kMs, 3 * kS, 3 * kS + 600 * kMs, std::nullopt).stream);
  EXPECT_EQ(s.state(), OffboardState::kSetpointsStale);
  // PX4's odometry stops: no PX4.
  EXPECT_FALSE(s.step(6 * kS, 6 * kS, 4 * kS, std::nullopt).stream);
  EXPECT_EQ(s.state(), OffboardState::kNoPx4);
}

TEST(OffboardSupervisor, AsksForOffboardAfterTheStreamRunsAndOnlyWhenConfigured) {
  OffboardConfig c;
  c.heartbeats_before_request = 10;
  Clocked quiet(c);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(quiet.tick(true, kPx4NavStatePosition).request_mode);
  EXPECT_EQ(quiet.supervisor.state(), OffboardState::kStreaming);

  c.request_offboard = true;
  c.request_arm = true;
  Clocked asking(c);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(asking.tick(true, kPx4NavStatePosition).request_mode);
  const OffboardActions a = asking.tick(true, kPx4NavStatePosition, /*armed=*/false);
  EXPECT_TRUE(a.request_mode);
  EXPECT_TRUE(a.request_arm);
  // Not again within request_retry_s, then again if PX4 has not switched.
  for (int i = 0; i < 19; ++i) EXPECT_FALSE(asking.tick(true, kPx4NavStatePosition).request_mode);
  const OffboardActions again = asking.tick(true, kPx4NavStatePosition, /*armed=*/true);
  EXPECT_TRUE(again.request_mode);
  EXPECT_FALSE(again.request_arm);  // armed already
  EXPECT_EQ(asking.supervisor.mode_requests(), 2u);
  EXPECT_EQ(asking.supervisor.arm_requests(), 1u);
  asking.tick(true, kPx4NavStateOffboard);
  EXPECT_EQ(asking.supervisor.state(), OffboardState::kOffboard);
  EXPECT_EQ(asking.supervisor.offboard_entries(), 1u);
}

TEST(OffboardSupervisor, APilotsTakeoverStandsUntilThePilotSelectsOffboardAgain) {
  OffboardConfig c;
  c.request_offboard = true;
  Clocked s(c);
  for (int i = 0; i < 12; ++i) s.tick(true, kPx4NavStatePosition);
  s.tick(true, kPx4NavStateOffboard);
  ASSERT_EQ(s.supervisor.state(), OffboardState::kOffboard);
  // The pilot switches to position mode while the stream runs.
  for (int i = 0; i < 100; ++i) {
    const OffboardActions a = s.tick(true, kPx4NavStatePosition);
    EXPECT_TRUE(a.stream);  // kept, so that the pilot can switch back
    EXPECT_FALSE(a.request_mode);
  }
  EXPECT_EQ(s.supervisor.state(), OffboardState::kOverridden);
  // Even across a pause of Tandem's setpoints.
  for (int i = 0; i < 20; ++i) s.tick(false, kPx4NavStatePosition);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kSetpointsStale);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(s.tick(true, kPx4NavStatePosition).request_mode);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kOverridden);
  // The pilot selects offboard again.
  s.tick(true, kPx4NavStateOffboard);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kOffboard);
  EXPECT_EQ(s.supervisor.mode_requests(), 1u);
}

TEST(OffboardSupervisor, AfterItsOwnStreamStoppedItAsksAgainWhenSetpointsReturn) {
  OffboardConfig c;
  c.request_offboard = true;
  Clocked s(c);
  for (int i = 0; i < 12; ++i) s.tick(true, kPx4NavStatePosition);
  s.tick(true, kPx4NavStateOffboard);
  // Tandem stops: the last setpoint is streamed until setpoint_timeout_s ...
  int streamed = 0;
  for (int i = 0; i < 20; ++i) streamed += s.tick(false, kPx4NavStateOffboard).stream ? 1 : 0;
  EXPECT_EQ(streamed, 10);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kSetpointsStale);
  // ... then PX4 loses the heartbeat and holds.
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(s.tick(false, kPx4NavStateLoiter).stream);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kSetpointsStale);
  // Tandem is back: the stream restarts, and after it has run, the request.
  int requests = 0;
  for (int i = 0; i < 12; ++i) requests += s.tick(true, kPx4NavStateLoiter).request_mode ? 1 : 0;
  EXPECT_EQ(requests, 1);
  EXPECT_EQ(s.supervisor.state(), OffboardState::kStreaming);
}

TEST(OffboardSupervisor, AnUnknownStatusIsNotATakeover) {
  OffboardConfig c;
  c.request_offboard = true;
  OffboardSupervisor s(c);
  std::int64_t t = 0;
  for (int i = 0; i < 12; ++i, t += 50 * kMs) s.step(t, t, t, Px4Status{true, kPx4NavStatePosition, t});
  s.step(t, t, t, Px4Status{true, kPx4NavStateOffboard, t});
  // The status stops arriving (its last one said offboard) but odometry goes on.
  const std::int64_t last_status = t;
  for (int i = 0; i < 100; ++i) {
    t += 50 * kMs;
    s.step(t, t, t, Px4Status{true, kPx4NavStateOffboard, last_status});
  }
  EXPECT_EQ(s.state(), OffboardState::kOffboard);
}

}  // namespace
}  // namespace tandem::bridge
