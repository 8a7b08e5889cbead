// px4_bridge's configuration (config/px4_bridge.yaml): the keys every node
// has (shared/dds/node_runtime.hpp), where PX4 is on DDS, how its local frame
// lies in Tandem's world, and the offboard supervisor (px4_offboard.hpp).
#pragma once

#include <Eigen/Core>

#include <string>

#include "bridges/px4/px4_offboard.hpp"
#include "shared/dds/node_runtime.hpp"

namespace tandem::bridge {

struct Px4BridgeConfig {
  dds::NodeBasics basics;
  std::string px4_namespace;  // PX4's uXRCE-DDS namespace ("" for none)
  // Where PX4's local origin (its EKF origin) lies in Tandem's world NED.
  Eigen::Vector3d px4_origin_in_world_m = Eigen::Vector3d::Zero();
  double stream_period_s = 0.05;  // offboard heartbeat and setpoint, 20 Hz (PX4 needs 2 Hz or more)
  double clock_window_s = 5.0;    // PX4's clock offset: the smallest delay over this window
  Px4Addresses addresses;
  OffboardConfig offboard;  // the "offboard" section
};

// Throws core::ConfigError naming the file, the key and what was expected.
Px4BridgeConfig load_px4_bridge_config(const std::string& path);

}  // namespace tandem::bridge
