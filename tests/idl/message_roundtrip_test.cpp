// Every message of the contract survives serialisation and back, field for
// field, through the generated PubSubType (the path DDS itself uses).
#include <gtest/gtest.h>

#include <cmath>

#include "shared/dds/topics.hpp"

namespace tandem::dds {
namespace {

template <class Msg>
Msg round_trip(Msg& original) {
  typename PubSubTypeOf<Msg>::type type;
  const std::uint32_t size = type.getSerializedSizeProvider(&original)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&original, &payload));
  EXPECT_LE(payload.length, size);
  Msg copy;
  EXPECT_TRUE(type.deserialize(&payload, &copy));
  return copy;
}

void fill_header(msg::MessageHeader& h) {
  h.stamp_ns(1'700'000'000'123'456'789ull);
  h.frame_id("world");
  h.sequence_number(4'000'000'000u);
  h.vehicle_id("usv1");
}

TEST(MessageRoundTrip, VesselState) {
  msg::VesselState m;
  fill_header(m.header());
  m.x_m(12.5);
  m.y_m(-3.25);
  m.psi_rad(-3.1);
  m.u_mps(1.6);
  m.v_mps(-0.02);
  m.r_radps(0.3);
  m.n_port_radps(103.9);
  m.n_starboard_radps(-101.7);
  m.energy_j(12345.0);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, UavState) {
  msg::UavState m;
  fill_header(m.header());
  m.position_m({1, 2, -30});
  m.velocity_mps({0.5, -0.5, 0.1});
  m.q_world_body({0.9, 0.1, -0.1, 0.4});
  m.angular_rate_radps({0.01, 0.02, -0.03});
  m.battery_fraction(0.8);
  m.airborne(true);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, CameraFrameWithDepthAndStereo) {
  msg::CameraFrame m;
  fill_header(m.header());
  m.intrinsics().width_px(64);
  m.intrinsics().height_px(48);
  m.intrinsics().fx_px(50);
  m.intrinsics().fy_px(51);
  m.intrinsics().cx_px(32);
  m.intrinsics().cy_px(24);
  m.intrinsics().distortion({0.1, -0.01, 0, 0, 0.001});
  m.encoding("rgb8");
  m.image().resize(64 * 48 * 3);
  for (std::size_t i = 0; i < m.image().size(); ++i) m.image()[i] = static_cast<std::uint8_t>(i * 7);
  m.depth_m().assign(64 * 48, 30.0f);
  m.depth_m()[5] = std::nanf("");
  m.image_right() = m.image();
  m.stereo_baseline_m(0.12);
  for (int i = 0; i < 16; ++i) m.T_world_camera()[i] = i * 0.5;
  const auto copy = round_trip(m);
  EXPECT_EQ(copy.image(), m.image());
  EXPECT_EQ(copy.image_right(), m.image_right());
  ASSERT_EQ(copy.depth_m().size(), m.depth_m().size());
  EXPECT_TRUE(std::isnan(copy.depth_m()[5]));  // NaN != NaN, so compare the rest by hand
  EXPECT_EQ(copy.depth_m()[6], 30.0f);
  EXPECT_EQ(copy.intrinsics(), m.intrinsics());
  EXPECT_EQ(copy.T_world_camera(), m.T_world_camera());
  EXPECT_EQ(copy.encoding(), "rgb8");
  EXPECT_EQ(copy.header(), m.header());
}

TEST(MessageRoundTrip, ObstacleCloud) {
  msg::ObstacleCloud m;
  fill_header(m.header());
  m.source(msg::OBSTACLE_SOURCE_USV_RANGE);
  m.sensor_origin_m({1, 2, -30});
  for (int i = 0; i < 3000; ++i) {
    m.points_xyz_m().push_back(i * 0.1f);
    if (i % 3 == 0) m.cluster_ids().push_back(static_cast<std::uint32_t>(i / 30));
  }
  m.cluster_count(100);
  m.voxel_size_m(0.25);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, ObstacleTracks) {
  msg::ObstacleTracks m;
  fill_header(m.header());
  for (std::uint32_t i = 0; i < 20; ++i) {
    msg::ObstacleTrack t;
    t.track_id(1000 + i);
    t.confirmed(i % 2 == 0);
    t.moving(i % 3 == 0);
    t.x_m(10.5 * i);
    t.y_m(-3.25 * i);
    t.vx_mps(1.5);
    t.vy_mps(-0.5);
    t.heading_rad(-0.3);
    t.length_m(14.0);
    t.width_m(5.0);
    for (std::size_t k = 0; k < 16; ++k) t.covariance()[k] = 0.01 * static_cast<double>(k);
    t.existence(0.99);
    t.age_s(12.5);
    t.since_update_s(0.5);
    t.hits(25);
    t.sources(msg::TRACK_SOURCE_UAV_CAMERA | msg::TRACK_SOURCE_USV_RANGE);
    t.name(i == 0 ? "ferry" : "");
    m.tracks().push_back(t);
  }
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, RangeScan) {
  msg::RangeScan m;
  fill_header(m.header());
  m.origin_x_m(1);
  m.origin_y_m(2);
  m.height_m(1.0);
  m.heading_rad(0.5);
  m.angle_min_rad(-1.5);
  m.angle_increment_rad(0.01);
  m.range_min_m(0.5);
  m.range_max_m(40);
  m.ranges_m({1.0f, 2.0f, INFINITY, 39.0f});
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, MissionGoal) {
  msg::MissionGoal m;
  fill_header(m.header());
  m.goal_id(3);
  m.x_m(50);
  m.y_m(20);
  m.psi_rad(1.0);
  m.heading_free(false);
  m.position_tolerance_m(1.5);
  m.heading_tolerance_rad(0.2);
  m.cruise_speed_mps(1.7);
  m.cancel(true);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, Trajectory) {
  msg::Trajectory m;
  fill_header(m.header());
  m.plan_id(9);
  m.goal_id(3);
  m.kind(msg::TRAJECTORY_KIND_OPTIMISED);
  for (int i = 0; i < 1000; ++i) {
    msg::TrajectoryPoint p;
    p.t_s(0.05 * i);
    p.x_m(i);
    p.y_m(-i);
    p.psi_rad(0.1);
    p.u_mps(1.6);
    p.v_mps(0.01);
    p.r_radps(0.02);
    p.tau_u_n(120);
    p.tau_r_nm(-5);
    m.points().push_back(p);
  }
  m.clearance_min_m(2.5);
  m.solver_status("optimised");
  m.trigger("obstacle on path");
  m.map_stamp_ns(1700000000123456789ULL);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, ThrusterCommand) {
  msg::ThrusterCommand m;
  fill_header(m.header());
  m.tau_u_n(130);
  m.tau_r_nm(-20);
  m.valid_for_s(0.5);
  m.plan_id(4);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, UavSetpoint) {
  msg::UavSetpoint m;
  fill_header(m.header());
  m.position_m({10, 5, -30});
  m.velocity_ff_mps({1.6, 0, 0});
  m.yaw_rad(0.7);
  EXPECT_EQ(round_trip(m), m);
}

TEST(MessageRoundTrip, NodeStatusWithKey) {
  msg::NodeStatus m;
  fill_header(m.header());
  m.node_name("usv_node");
  m.state("tracking");
  m.health(msg::HEALTH_WARN);
  m.detail("uav lost");
  m.uptime_s(12.5);
  m.pid(4242);
  msg::StatusValue v;
  v.key("clouds_rejected_nan");
  v.value(3);
  m.values().push_back(v);
  EXPECT_EQ(round_trip(m), m);

  // The key is the node name: two samples of one node share an instance.
  msg::NodeStatusPubSubType type;
  EXPECT_TRUE(type.m_isGetKeyDefined);
  eprosima::fastrtps::rtps::InstanceHandle_t a, b, c;
  msg::NodeStatus other = m;
  other.state("arrived");
  msg::NodeStatus third = m;
  third.node_name("uav_node");
  type.getKey(&m, &a);
  type.getKey(&other, &b);
  type.getKey(&third, &c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(MessageRoundTrip, Clock) {
  msg::Clock m;
  fill_header(m.header());
  m.elapsed_ns(123'456'789'000ull);
  m.real_time_factor(10.0);
  m.paused(false);
  EXPECT_EQ(round_trip(m), m);
}

}  // namespace
}  // namespace tandem::dds
