#include "usv_node/planning/path_planner.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>

#include <algorithm>
#include <chrono>

#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {

namespace ob = ompl::base;

namespace {
const PlannerConfig& validated(const PlannerConfig& config) {
  validate(config);
  return config;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PathPlanner::PathPlanner(const core::DistanceField& field, const core::OtterModel& model, const PlannerConfig& config)
    : config_(validated(config)),
      model_(model),
      design_turn_(tightest_steady_turn(model_, config.planning_speed_mps, config.turn)),
      checker_(field, config.footprint.inflation_radius_m(), config.collision_min_step_m),
      traffic_(config.traffic, config.footprint.inflation_radius_m()) {
  si_ = make_space_information(checker_, config_.motion_model, turning_radius_m(), config_.ompl_check_resolution_m);
  planner_ = std::make_shared<LatticePlanner>(si_, config_, turning_radius_m(),
                                              derive_repertoire(model_, config_, design_turn_));
  builder_ = std::make_unique<TrajectoryBuilder>(model_, config_, design_turn_, planner_->primitives().heading_rates());
}

void PathPlanner::map_changed() { planner_->map_changed(); }

PlanResult PathPlanner::plan(const PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
  ob::State* start = si_->allocState();
  to_state(request.start, start);
  pdef->addStartState(start);
  si_->freeState(start);
  pdef->setGoal(std::make_shared<PoseGoalRegion>(si_, request.goal));
  pdef->setOptimizationObjective(std::make_shared<PathLengthObjective>(si_));
  planner_->setProblemDefinition(pdef);
  traffic_.set(request.vessels);
  traffic_.classify(request.start, std::max(request.start_speed_mps, config_.planning_speed_mps));
  planner_->set_traffic(traffic_.empty() ? nullptr : &traffic_);
  const double budget = request.time_budget_s > 0.0 ? request.time_budget_s : config_.time_budget_s;
  planner_->solve(ob::timedPlannerTerminationCondition(budget));
  // Nothing clear of the vessels with the margin: the same search with the
  // margin spent (the keep-outs down to the vessels' extent, the hull's
  // inflation and the predictions' uncertainty). Giving way closely beats
  // stopping on a vessel's track because no plan was found.
  bool margin_spent = false;
  if (!traffic_.empty() && is_partial(planner_->last_report().status) && traffic_.config().margin_m > 0.0) {
    const Traffic tight = traffic_.without_margin();
    planner_->set_traffic(&tight);
    planner_->solve(ob::timedPlannerTerminationCondition(std::max(0.5 * budget, budget - seconds_since(t0))));
    planner_->set_traffic(&traffic_);
    margin_spent = true;
  }
  const LatticeSolveReport& report = planner_->last_report();

  PlanResult result;
  result.status = report.status;
  result.reason = report.reason;
  result.traffic_margin_spent = margin_spent;
  if (margin_spent) result.reason += " (clear of the vessels without the traffic margin only)";
  result.path = report.path;
  result.expansions = report.search.expansions;
  result.heuristic_recomputed = report.heuristic_recomputed;
  const auto t1 = std::chrono::steady_clock::now();
  if (!result.path.empty()) {
    result.trajectory = builder_->build(result.path, request.start_speed_mps, request.max_speed_mps);
  } else if (result.status == PlanStatus::kAlreadyAtGoal) {
    TrajectoryPoint p;
    p.x_m = request.start.x_m;
    p.y_m = request.start.y_m;
    p.psi_rad = wrap_angle(request.start.psi_rad);
    result.trajectory.push_back(p);
  }
  result.trajectory_time_s = seconds_since(t1);
  result.total_time_s = seconds_since(t0);
  return result;
}

}  // namespace tandem::usv
