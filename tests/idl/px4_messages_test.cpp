// PX4's messages as Tandem mirrors them (idl/px4/): the bytes on the wire
// are where px4_msgs puts them, since a PX4 peer decodes by position, not by
// name. Offsets are those of the CDR body (after the 4-byte encapsulation),
// worked out by hand from px4_msgs' field order and CDR's alignment.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "shared/dds/px4_topics.hpp"

namespace tandem::dds {
namespace {

constexpr std::uint32_t kEncapsulation = 4;

template <class Msg>
std::vector<std::uint8_t> cdr_body(Msg& message) {
  typename PubSubTypeOf<Msg>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  EXPECT_TRUE(type.serialize(&message, &payload));
  return std::vector<std::uint8_t>(payload.data + kEncapsulation, payload.data + payload.length);
}

template <class T>
T at(const std::vector<std::uint8_t>& body, std::size_t offset) {
  T value;
  std::memcpy(&value, body.data() + offset, sizeof(T));
  return value;
}

TEST(Px4Messages, VehicleOdometryHasPx4sLayout) {
  px4::VehicleOdometry_ m;
  m.timestamp(111);
  m.timestamp_sample(222);
  m.pose_frame(1);
  m.position({1.5f, 2.5f, -3.5f});
  m.q({1.0f, 0.0f, 0.0f, 0.25f});
  m.velocity_frame(3);
  m.velocity({4.0f, 5.0f, 6.0f});
  m.angular_velocity({0.1f, 0.2f, 0.3f});
  m.velocity_variance({7.0f, 8.0f, 9.0f});
  m.reset_counter(5);
  m.quality(-1);
  const auto b = cdr_body(m);
  ASSERT_GE(b.size(), 114u);
  EXPECT_EQ(at<std::uint64_t>(b, 0), 111u);
  EXPECT_EQ(at<std::uint64_t>(b, 8), 222u);
  EXPECT_EQ(b[16], 1);                // pose_frame
  EXPECT_EQ(at<float>(b, 20), 1.5f);  // position, aligned to 4
  EXPECT_EQ(at<float>(b, 28), -3.5f);
  EXPECT_EQ(at<float>(b, 44), 0.25f);               // q[3]
  EXPECT_EQ(b[48], 3);                              // velocity_frame
  EXPECT_EQ(at<float>(b, 52), 4.0f);                // velocity
  EXPECT_EQ(at<float>(b, 64), 0.1f);                // angular_velocity
  EXPECT_EQ(at<float>(b, 108), 9.0f);               // velocity_variance[2]
  EXPECT_EQ(b[112], 5);                             // reset_counter
  EXPECT_EQ(static_cast<std::int8_t>(b[113]), -1);  // quality
}

TEST(Px4Messages, TrajectorySetpointOffboardControlModeAndVehicleCommandHavePx4sLayout) {
  px4::TrajectorySetpoint_ s;
  s.timestamp(9);
  s.position({1.0f, 2.0f, 3.0f});
  s.jerk({0.0f, 0.0f, 12.0f});
  s.yaw(0.5f);
  s.yawspeed(-0.5f);
  const auto sb = cdr_body(s);
  EXPECT_EQ(sb.size(), 8u + 12 * 4 + 4 + 4);
  EXPECT_EQ(at<float>(sb, 8), 1.0f);
  EXPECT_EQ(at<float>(sb, 52), 12.0f);  // jerk[2]
  EXPECT_EQ(at<float>(sb, 56), 0.5f);   // yaw
  EXPECT_EQ(at<float>(sb, 60), -0.5f);  // yawspeed

  px4::OffboardControlMode_ o;
  o.position(true);
  o.actuator(true);
  const auto ob = cdr_body(o);
  EXPECT_EQ(ob.size(), 8u + 6);
  EXPECT_EQ(ob[8], 1);   // position
  EXPECT_EQ(ob[13], 1);  // actuator, the sixth flag

  px4::VehicleCommand_ c;
  c.param1(1.0f);
  c.param2(6.0f);
  c.param5(47.5);
  c.param7(3.0f);
  c.command(176);
  c.target_system(1);
  c.source_component(300);
  c.confirmation(2);
  c.from_external(true);
  const auto cb = cdr_body(c);
  EXPECT_EQ(at<float>(cb, 8), 1.0f);           // param1
  EXPECT_EQ(at<float>(cb, 12), 6.0f);          // param2
  EXPECT_EQ(at<double>(cb, 24), 47.5);         // param5, aligned to 8
  EXPECT_EQ(at<float>(cb, 40), 3.0f);          // param7
  EXPECT_EQ(at<std::uint32_t>(cb, 44), 176u);  // command
  EXPECT_EQ(cb[48], 1);                        // target_system
  EXPECT_EQ(at<std::uint16_t>(cb, 52), 300u);  // source_component, aligned to 2
  EXPECT_EQ(cb[54], 2);                        // confirmation
  EXPECT_EQ(cb[55], 1);                        // from_external
}

TEST(Px4Messages, ALongerVehicleStatusFromPx4ReadsIntoItsLeadingFields) {
  px4::VehicleStatus_ full;
  full.timestamp(1000);
  full.takeoff_time(900);
  full.arming_state(2);
  full.nav_state_timestamp(950);
  full.nav_state_user_intention(14);
  full.nav_state(14);
  PubSubTypeOf<px4::VehicleStatus_>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(512);
  ASSERT_TRUE(type.serialize(&full, &payload));
  // PX4's sample goes on with fields Tandem does not mirror.
  const std::uint32_t mirrored = payload.length;
  for (std::uint32_t i = 0; i < 60; ++i) payload.data[mirrored + i] = static_cast<std::uint8_t>(0xA0 + i);
  payload.length = mirrored + 60;
  px4::VehicleStatus_ read;
  ASSERT_TRUE(type.deserialize(&payload, &read));
  EXPECT_EQ(read, full);
}

}  // namespace
}  // namespace tandem::dds
