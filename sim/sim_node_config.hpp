// sim_node's configuration (config/sim_node.yaml).
#pragma once

#include <string>

#include "shared/core/otter_model.hpp"
#include "shared/dds/node_runtime.hpp"
#include "sim/hull_plant.hpp"

namespace tandem::sim {

struct ScenarioGoal {
  double x_m = 60.0;
  double y_m = 0.0;
  double psi_rad = 0.0;
  bool heading_free = true;
  double tolerance_m = 2.0;
  double cruise_speed_mps = 1.6;
};

struct SimNodeConfig {
  dds::NodeBasics basics;  // node_name defaults to "sim_node", vehicle_id to "usv1"
  std::string vessel_params_file;        // the hull's YAML (relative to the config file)
  core::OtterParams vessel;              // loaded from vessel_params_file
  HullPlantConfig hull;
  double publish_period_s = 0.05;        // VesselState and Clock
  double real_time_factor = 1.0;         // simulated seconds per wall-clock second
  std::string uav_id = "uav1";
  bool publish_goal = true;              // stand in for the operator: publish the goal below
  ScenarioGoal goal;
};

// Loads and validates; throws core::ConfigError naming file, key and expectation.
SimNodeConfig load_sim_node_config(const std::string& path);

}  // namespace tandem::sim
