// One mission in one process, on simulated time, as fast as the CPU allows.
//
// The same pieces as the three nodes, stepped together the way sim_node's
// lockstep mode steps them over DDS: every control period the simulator's
// sensors report, the UAV's perception turns the camera frame into an
// obstacle cloud, the USV's map and planner take their inputs (the planning
// worker stepped on this thread, so runs are deterministic), usv_node's
// mission controller answers the vessel's state with thrust, the UAV's
// guidance answers it with a setpoint, and the world advances. Messages go
// through the nodes' own conversions (sim_messages, camera_frame_source,
// usv_messages), and the record is the recorder's (MissionLogBuilder), so a
// report is measured by the same code as a run over DDS.
#pragma once

#include <functional>
#include <string>

#include "sim/sim_node_config.hpp"
#include "tools/mission_log.hpp"
#include "uav_node/uav_node_config.hpp"
#include "usv_node/usv_node_config.hpp"

namespace tandem::runner {

enum class ObstacleSource {
  kCamera,  // the UAV's perception on the simulator's camera frames (the nodes' default)
  kTruth,   // the simulator's ground-truth clouds of what the camera sees
  kNone,    // no UAV map: the USV's range scans alone
};
ObstacleSource obstacle_source_from_string(const std::string& name);  // camera, truth, none

struct RunnerConfig {
  sim::SimNodeConfig sim;  // the scenario, the simulation, sensor periods (lockstep_period_s is the step)
  uav::UavNodeConfig uav;
  usv::UsvNodeConfig usv;
  ObstacleSource obstacles = ObstacleSource::kCamera;
  double timeout_s = 300.0;  // simulated
};

// The nodes' configuration files (paths as in config/): sim_node.yaml with
// `scenario_file` (empty: its own), uav_node.yaml and usv_node.yaml.
RunnerConfig load_runner_config(const std::string& config_dir, const std::string& scenario_file = "");

struct RunResult {
  report::MissionLog log;
  bool arrived = false;
  std::string final_state;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  bool collided = false;     // the hull touched a true obstacle
  std::uint64_t frames = 0;  // camera frames processed
};

// Runs until the USV arrives at the last goal, or timeout_s. `progress`
// (optional) is called once per simulated second with the time and the
// mission's state.
RunResult run_mission(
    const RunnerConfig& config,
    const std::function<void(double t_s, const std::string& state, double distance_to_go_m)>& progress = {});

}  // namespace tandem::runner
