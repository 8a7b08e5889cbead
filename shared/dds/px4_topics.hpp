// PX4's topics as its uXRCE-DDS bridge puts them on DDS: a ROS 2 topic
// `fmu/out/vehicle_odometry` is the DDS topic `rt/fmu/out/vehicle_odometry`
// (with PX4's namespace, if it has one, after "rt/"), of the type
// px4_msgs::msg::dds_::VehicleOdometry_ (idl/px4/). px4_bridge speaks them on
// the drone, sim_node's PX4 emulation in the simulator.
#pragma once

#include <string>

#include "OffboardControlModePubSubTypes.h"
#include "TrajectorySetpointPubSubTypes.h"
#include "VehicleCommandPubSubTypes.h"
#include "VehicleOdometryPubSubTypes.h"
#include "VehicleStatusPubSubTypes.h"
#include "shared/dds/topics.hpp"

namespace tandem::dds {

namespace px4 = px4_msgs::msg::dds_;

#define TANDEM_PX4_PUBSUB_TYPE(Msg)    \
  template <>                          \
  struct PubSubTypeOf<px4::Msg> {      \
    using type = px4::Msg##PubSubType; \
  };
TANDEM_PX4_PUBSUB_TYPE(VehicleOdometry_)
TANDEM_PX4_PUBSUB_TYPE(VehicleStatus_)
TANDEM_PX4_PUBSUB_TYPE(TrajectorySetpoint_)
TANDEM_PX4_PUBSUB_TYPE(OffboardControlMode_)
TANDEM_PX4_PUBSUB_TYPE(VehicleCommand_)
#undef TANDEM_PX4_PUBSUB_TYPE

// The names of one PX4's topics. `px4_namespace` is PX4's uXRCE-DDS
// namespace ("" for none, "px4_1" for a second vehicle, ...). The Topic
// values point into this object: keep it alive while they are used.
class Px4Topics {
 public:
  explicit Px4Topics(const std::string& px4_namespace = "")
      : prefix_("rt/" + (px4_namespace.empty() ? std::string() : px4_namespace + "/")),
        odometry_(prefix_ + "fmu/out/vehicle_odometry"),
        status_(prefix_ + "fmu/out/vehicle_status"),
        setpoint_(prefix_ + "fmu/in/trajectory_setpoint"),
        offboard_(prefix_ + "fmu/in/offboard_control_mode"),
        command_(prefix_ + "fmu/in/vehicle_command") {}

  Topic<px4::VehicleOdometry_> odometry() const { return {odometry_.c_str(), QosClass::kPx4Out}; }
  Topic<px4::VehicleStatus_> status() const { return {status_.c_str(), QosClass::kPx4Out}; }
  Topic<px4::TrajectorySetpoint_> trajectory_setpoint() const { return {setpoint_.c_str(), QosClass::kPx4In}; }
  Topic<px4::OffboardControlMode_> offboard_control_mode() const { return {offboard_.c_str(), QosClass::kPx4In}; }
  Topic<px4::VehicleCommand_> vehicle_command() const { return {command_.c_str(), QosClass::kPx4In}; }

 private:
  std::string prefix_, odometry_, status_, setpoint_, offboard_, command_;
};

}  // namespace tandem::dds
