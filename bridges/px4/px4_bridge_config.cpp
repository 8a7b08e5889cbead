#include "bridges/px4/px4_bridge_config.hpp"

#include <cmath>
#include <vector>

namespace tandem::bridge {

Px4BridgeConfig load_px4_bridge_config(const std::string& path) {
  Px4BridgeConfig c;
  c.basics.node_name = "px4_bridge";
  c.basics.vehicle_id = "uav1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, c.basics);
  reader.read("px4_namespace", c.px4_namespace);
  std::vector<double> origin{0.0, 0.0, 0.0};
  reader.read("px4_origin_in_world_m", origin, core::has_size(3, "north, east, down"));
  c.px4_origin_in_world_m = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  reader.read("stream_period_s", c.stream_period_s, core::in_range(0.005, 0.4));
  reader.read("clock_window_s", c.clock_window_s, core::in_range(0.1, 600.0));
  auto ids = reader.section("mavlink");
  ids.read("target_system", c.addresses.target_system, core::in_range(0, 255));
  ids.read("target_component", c.addresses.target_component, core::in_range(0, 255));
  ids.read("source_system", c.addresses.source_system, core::in_range(0, 255));
  ids.read("source_component", c.addresses.source_component, core::in_range(0, 65535));
  auto off = reader.section("offboard");
  OffboardConfig& o = c.offboard;
  off.read("setpoint_timeout_s", o.setpoint_timeout_s, core::in_range(0.05, 10.0));
  off.read("odometry_timeout_s", o.odometry_timeout_s, core::in_range(0.05, 10.0));
  off.read("status_timeout_s", o.status_timeout_s, core::in_range(0.1, 30.0));
  off.read("heartbeats_before_request", o.heartbeats_before_request, core::in_range(1, 1000));
  off.read("request_offboard", o.request_offboard);
  off.read("request_arm", o.request_arm);
  off.read("request_retry_s", o.request_retry_s, core::in_range(0.1, 60.0));
  reader.finish();
  return c;
}

}  // namespace tandem::bridge
