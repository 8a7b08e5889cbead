// usv_node's configuration (config/usv_node.yaml).
#pragma once

#include <string>

#include "shared/core/otter_model.hpp"
#include "shared/dds/node_runtime.hpp"
#include "usv_node/goal_arbiter.hpp"
#include "usv_node/input_validation.hpp"
#include "usv_node/mission_controller.hpp"
#include "usv_node/planning_worker.hpp"

namespace tandem::usv {

struct UsvNodeConfig {
  dds::NodeBasics basics;  // node_name defaults to "usv_node", vehicle_id to "usv1"
  std::string vessel_params_file;
  core::OtterParams vessel;
  double control_period_s = 0.1;           // thruster commands at this period
  double command_valid_for_s = 0.5;        // the vessel side zeroes thrust after this without news
  double state_timeout_s = 1.0;            // no VesselState for this long: stop commanding thrust
  double progress_log_period_s = 2.0;      // a progress line in the log this often (0: never)
  std::string uav_node_name = "uav_node";  // the UAV's node, whose loss slows the vessel down
  InputLimits inputs;                      // what ObstacleClouds and MissionGoals must satisfy
  GoalLimits goals;                        // which MissionGoal is taken (goal_arbiter.hpp)
  // At start, goals are gathered this long (wall time) before the newest is
  // taken, so that the order in which latched goals arrive does not matter.
  // Not on simulated time, where the simulator's steps wait for the node.
  double goal_settle_s = 1.0;
  double max_map_mib = 2048.0;    // a goal's area whose map would need more is refused (map.max_memory_mib)
  std::string state_file;         // what the node keeps across restarts (state_file.hpp); "": nothing
  MissionConfig mission;          // the state machine, replan triggers and the tracker
  PlanningWorkerConfig planning;  // the map (area, resolution, margins) and the planner
};

UsvNodeConfig load_usv_node_config(const std::string& path);

}  // namespace tandem::usv
