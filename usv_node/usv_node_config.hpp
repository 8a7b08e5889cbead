// usv_node's configuration (config/usv_node.yaml).
#pragma once

#include <string>

#include "shared/core/otter_model.hpp"
#include "shared/dds/node_runtime.hpp"
#include "usv_node/control/nmpc_tracker.hpp"
#include "usv_node/control/pid_los_tracker.hpp"
#include "usv_node/goal_seeking_controller.hpp"
#include "usv_node/path_follower.hpp"
#include "usv_node/planning_worker.hpp"

namespace tandem::usv {

struct UsvNodeConfig {
  dds::NodeBasics basics;  // node_name defaults to "usv_node", vehicle_id to "usv1"
  std::string vessel_params_file;
  core::OtterParams vessel;
  double control_period_s = 0.1;       // thruster commands at this period
  double command_valid_for_s = 0.5;    // the vessel side zeroes thrust after this without news
  double state_timeout_s = 1.0;        // no VesselState for this long: stop commanding thrust
  double default_cruise_speed_mps = 1.6;
  // A replan begins where the tracked reference will be this far ahead (s):
  // longer than planning and optimising take, so the hull does not jerk.
  double replan_lead_s = 1.0;
  // Plan again (from the hull's pose) when the tracking error passes this (m).
  double replan_tracking_error_m = 1.5;
  double progress_log_period_s = 2.0;  // a progress line in the log this often (0: never)
  GoalSeekingConfig goal_seeking;
  PathFollowerConfig path_following;
  // How the plan is tracked: "nmpc" (the seed's tracker), "pid" (its PID +
  // line-of-sight baseline) or "path_follower" (look-ahead on the path only).
  std::string tracker = "nmpc";
  NmpcConfig nmpc;
  PidConfig pid;
  PlanningWorkerConfig planning;  // the map (area, resolution, margins) and the planner
};

UsvNodeConfig load_usv_node_config(const std::string& path);

}  // namespace tandem::usv
