// The planner as usv_node uses it: build it once on the map's distance field
// and the hull model, then plan(start, goal) whenever a plan is needed.
//
//   core::DistanceField field(geometry);           // owned by the mapping
//   field.compute(grid);
//   PathPlanner planner(field, core::OtterModel(params), load_planner_config(path));
//   PlanRequest request;
//   request.start = {x, y, psi};
//   request.start_speed_mps = u;                   // or 0 from rest
//   request.goal.pose = {gx, gy, 0.0};             // heading_free by default
//   PlanResult result = planner.plan(request);
//   if (result.ok()) use(result.trajectory);       // X_ref every 0.05 s
//   else log(to_string(result.status), result.reason);   // partial path in result.path
//   ...
//   field.compute(new_grid); planner.map_changed();   // after every map update
//
// Inside: the hull's turning radius at the planning speed (hull_turning.hpp),
// OMPL's Dubins / Reeds-Shepp space with the grid behind its validity
// checker (ompl_bridge.hpp), the LatticePlanner (an OMPL planner) and the
// TrajectoryBuilder. space_information() gives OMPL's own planners the very
// same problem. One plan() at a time (not thread-safe); buffers are sized at
// construction and reused.
#pragma once

#include <ompl/base/SpaceInformation.h>

#include <memory>
#include <string>

#include "shared/core/distance_field.hpp"
#include "shared/core/otter_model.hpp"
#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/lattice_planner.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/traffic.hpp"
#include "usv_node/planning/trajectory_builder.hpp"

namespace tandem::usv {

struct PlanRequest {
  Pose2 start;
  double start_speed_mps = 0.0;  // the vessel's surge speed now (0: from rest)
  PlanGoal goal;
  double time_budget_s = 0.0;  // 0: PlannerConfig::time_budget_s
  // The trajectory sails no faster than this (on the path planned at the
  // planning speed): infinity, the planning speed.
  double max_speed_mps = std::numeric_limits<double>::infinity();
  // The moving vessels, predicted from the plan's start (traffic.hpp): the
  // plan keeps out of each where it will be when the hull gets there.
  std::vector<PredictedVessel> vessels;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidRequest;
  std::string reason;     // always set: what happened, in words
  Path path;              // to the goal; for partial statuses the best partial path
  Trajectory trajectory;  // along `path`; a single sample at the start for kAlreadyAtGoal
  int expansions = 0;
  bool heuristic_recomputed = false;
  double trajectory_time_s = 0.0;
  double total_time_s = 0.0;
  // No path kept the traffic margin (TrafficConfig::margin_m) from the
  // vessels: this one keeps out of their keep-outs without it.
  bool traffic_margin_spent = false;

  bool ok() const { return status == PlanStatus::kSuccess || status == PlanStatus::kAlreadyAtGoal; }
  bool partial() const { return is_partial(status); }
};

class PathPlanner {
 public:
  // `field` must outlive the planner; call map_changed() after recomputing
  // it. Throws std::invalid_argument for a bad config or a planning speed the
  // hull cannot reach.
  PathPlanner(const core::DistanceField& field, const core::OtterModel& model, const PlannerConfig& config);

  PlanResult plan(const PlanRequest& request);
  void map_changed();

  // The tightest steady turn's radius at the planning speed.
  double turning_radius_m() const { return design_turn_.radius_m(); }
  const PlannerConfig& config() const { return config_; }
  const GridCollisionChecker& collision_checker() const { return checker_; }
  const ompl::base::SpaceInformationPtr& space_information() const { return si_; }
  LatticePlanner& lattice_planner() { return *planner_; }
  const TrajectoryBuilder& trajectory_builder() const { return *builder_; }

 private:
  PlannerConfig config_;
  core::OtterModel model_;
  SteadyMotion design_turn_;
  GridCollisionChecker checker_;
  ompl::base::SpaceInformationPtr si_;
  std::shared_ptr<LatticePlanner> planner_;
  std::unique_ptr<TrajectoryBuilder> builder_;
  Traffic traffic_;
};

}  // namespace tandem::usv
