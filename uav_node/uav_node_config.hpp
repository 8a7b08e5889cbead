// uav_node's configuration (config/uav_node.yaml).
#pragma once

#include <string>

#include "shared/dds/node_runtime.hpp"
#include "uav_node/overhead_guidance.hpp"

namespace tandem::uav {

struct UavNodeConfig {
  dds::NodeBasics basics;  // node_name defaults to "uav_node", vehicle_id to "uav1"
  std::string usv_id = "usv1";        // the vessel this UAV serves
  double guidance_period_s = 0.1;     // setpoints at this period
  double state_timeout_s = 1.0;       // no VesselState this long: hold position (no setpoints)
  OverheadGuidanceConfig guidance;
};

UavNodeConfig load_uav_node_config(const std::string& path);

}  // namespace tandem::uav
