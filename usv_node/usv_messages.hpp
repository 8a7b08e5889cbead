// Tandem's messages <-> usv_node's middleware-free inputs and outputs.
#pragma once

#include <cstdint>
#include <vector>

#include "MissionGoal.h"
#include "ObstacleCloud.h"
#include "RangeScan.h"
#include "Trajectory.h"
#include "usv_node/map_fusion.hpp"
#include "usv_node/planning_worker.hpp"

namespace tandem::usv {

// Obstacle points (x, y) at least `min_height_m` above the water, and the
// observed region. Non-finite points are dropped.
CloudInput cloud_input_of(const msg::ObstacleCloud& cloud, double min_height_m);
ScanInput scan_input_of(const msg::RangeScan& scan);
PlanGoal plan_goal_of(const msg::MissionGoal& goal);
// The plan as a Trajectory message (header left to the caller): the
// planner's trajectory for TRAJECTORY_KIND_INITIAL, the optimiser's for
// TRAJECTORY_KIND_OPTIMISED (with its status and clearance).
void fill_trajectory(const PlanUpdate& plan, msg::TrajectoryKind kind, msg::Trajectory& out);

// The Trajectory messages a plan's updates add, each once: its initial
// trajectory the first time a successful plan is seen, its optimised one
// when the optimiser found it feasible. A failed plan adds none, so a late
// joiner of the plan topic (transient local, depth 2) gets the plan in
// force. usv_node publishes them; the in-process runner records them.
class PlanMessages {
 public:
  // The messages `update` adds, headers left to the caller (valid until the next call).
  std::vector<msg::Trajectory>& of(const PlanUpdate& update);

 private:
  std::uint32_t initial_sent_ = 0;  // plan id of the last initial trajectory added
  std::vector<msg::Trajectory> out_;
};

}  // namespace tandem::usv
