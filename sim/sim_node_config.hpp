// sim_node's configuration (config/sim_node.yaml).
#pragma once

#include <string>

#include "shared/core/otter_model.hpp"
#include "shared/dds/node_runtime.hpp"
#include "sim/otter_emulator.hpp"
#include "sim/px4_emulator.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace tandem::sim {

enum class SimMode {
  kRealTime,  // simulated time runs with the wall clock (times real_time_factor)
  kLockstep,  // each step waits for the USV's command to the last state: as fast as both can go
};

struct SimNodeConfig {
  dds::NodeBasics basics;  // node_name defaults to "sim_node", vehicle_id to "usv1"
  std::string uav_id = "uav1";
  std::string scenario_file;  // relative to the config file
  Scenario scenario;          // loaded from scenario_file
  std::string vessel_params_file;
  core::OtterParams vessel;
  SimulationConfig simulation;

  SimMode mode = SimMode::kRealTime;
  double real_time_factor = 1.0;          // kRealTime: simulated seconds per wall second
  double state_period_s = 0.05;           // VesselState (true and estimated), UavState, Clock
  double camera_period_s = 0.1;           // CameraFrame; 0: no camera
  double scan_period_s = 0.1;             // RangeScan; 0: no scan
  double command_watchdog_s = 0.5;        // no ThrusterCommand this long: zero thrust
  double lockstep_period_s = 0.1;         // kLockstep: simulated time between handshakes
  double lockstep_timeout_s = 2.0;        // kLockstep: wall time to wait for a command
  double lockstep_wait_for_usv_s = 10.0;  // kLockstep: wall time to wait for the USV at start
  double duration_s = 0.0;                // simulated seconds to run; 0: until stopped
  bool publish_goal = true;               // stand in for the operator: publish the scenario's goal and its goal changes
  // Ground-truth obstacle clouds of what the camera sees (a perfect perception).
  bool ground_truth_obstacles = false;
  double ground_truth_period_s = 0.5;
  double ground_truth_spacing_m = 0.25;
  bool otter_emulator_enabled = false;  // serve the Otter's own TCP interface on 127.0.0.1
  OtterEmulatorConfig otter_emulator;
  bool px4_emulator_enabled = false;  // the UAV behind PX4's DDS topics (px4_bridge), not Tandem's
  Px4EmulatorConfig px4_emulator;
};

// Loads and validates; `scenario_override` (when not empty) replaces the
// scenario file. Throws core::ConfigError naming file, key and expectation.
SimNodeConfig load_sim_node_config(const std::string& path, const std::string& scenario_override = "");

}  // namespace tandem::sim
