// Tandem's messages <-> usv_node's middleware-free inputs and outputs.
#pragma once

#include <cstdint>
#include <vector>

#include "MissionGoal.h"
#include "ObstacleCloud.h"
#include "ObstacleTracks.h"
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
// The tracker's tracks as an ObstacleTracks message (header left to the caller).
void fill_tracks(const TrackSnapshot& snapshot, msg::ObstacleTracks& out);
// The plan as a Trajectory message (header left to the caller): the
// planner's trajectory for TRAJECTORY_KIND_INITIAL, the optimiser's for
// TRAJECTORY_KIND_OPTIMISED (with its status and clearance).
void fill_trajectory(const PlanUpdate& plan, msg::TrajectoryKind kind, msg::Trajectory& out);

// The Trajectory messages a plan's updates add, each once, always as a pair
// under the plan's id: its initial trajectory the first time a successful
// plan is seen, then its optimised one when the optimiser is done (without
// points, and "not_optimised: ..." in solver_status, when the optimiser
// found no feasible trajectory or is off, or when a newer plan replaced it
// before the optimiser was done). A failed plan adds none, so a
// late joiner of the plan topic (transient local, depth 2) gets the plan in
// force. usv_node publishes them; the in-process runner records them.
class PlanMessages {
 public:
  // The messages `update` adds, headers left to the caller (valid until the next call).
  std::vector<msg::Trajectory>& of(const PlanUpdate& update);
  // The pair that says a goal was cancelled: plan id 0, no points,
  // solver_status "cancelled", so a late joiner sees no plan in force.
  std::vector<msg::Trajectory>& cancelled(std::uint32_t goal_id);

 private:
  std::uint32_t initial_sent_ = 0;    // plan id of the last initial trajectory added
  std::uint32_t optimised_sent_ = 0;  // plan id of the last optimised trajectory added
  msg::Trajectory last_initial_;      // the last initial trajectory added, without its points
  std::vector<msg::Trajectory> out_;
};

}  // namespace tandem::usv
