// Tandem's path planner as an OMPL planner: Hybrid A* on a state lattice
// (hybrid_astar.hpp) over OMPL's Dubins or Reeds-Shepp space, with the grid
// behind OMPL's validity checker (ompl_bridge.hpp). Anything OMPL's own
// planners solve, it solves, from the same ProblemDefinition:
//
//   auto si = make_space_information(checker, MotionModelKind::kDubins, radius, 0.1);
//   auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
//   pdef->addStartState(start);
//   pdef->setGoal(std::make_shared<PoseGoalRegion>(si, goal));
//   LatticePlanner planner(si, config, radius);
//   planner.setProblemDefinition(pdef);
//   planner.solve(ompl::base::timedPlannerTerminationCondition(0.5));
//
// Goals: PoseGoalRegion (any tolerance, heading free or not) or OMPL's
// GoalState (its threshold as the tolerance). Besides OMPL's PathGeometric
// it keeps a report of the last solve: Tandem's status with a reason, the
// exact arc-and-line path, and statistics.
#pragma once

#include <ompl/base/Planner.h>

#include <memory>
#include <string>
#include <vector>

#include "usv_node/planning/analytic_expansion.hpp"
#include "usv_node/planning/hybrid_astar.hpp"
#include "usv_node/planning/motion_primitives.hpp"
#include "usv_node/planning/nonholonomic_heuristic.hpp"
#include "usv_node/planning/obstacle_heuristic.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/path_shortcutter.hpp"
#include "usv_node/planning/planner_config.hpp"

namespace tandem::usv {

enum class PlanStatus {
  kSuccess,        // path to the goal region
  kAlreadyAtGoal,  // the start lies in the goal region: nothing to do
  kStartOutsideMap,
  kStartInCollision,
  kGoalOutsideMap,
  kGoalInCollision,
  kTimeBudgetExceeded,  // partial path: towards the goal, as far as the search got
  kNoPathExists,        // partial path: the goal cannot be reached from the start
  kNodeLimitReached,    // partial path: SearchConfig::max_expansions
  kInvalidRequest,      // no start, an unsupported goal, a non-finite pose
};
const char* to_string(PlanStatus status);
// True for the statuses that come with a partial path.
bool is_partial(PlanStatus status);

struct LatticeSolveReport {
  PlanStatus status = PlanStatus::kInvalidRequest;
  std::string reason;
  Path path;  // empty unless success or partial
  PlanGoal goal;
  SearchResult search;  // statistics; search.path is the path before shortcutting
  bool heuristic_recomputed = false;
};

class LatticePlanner : public ompl::base::Planner {
 public:
  // `si` from make_space_information() with the same motion model and radius
  // (checked: std::invalid_argument otherwise).
  // `repertoire`: the motions beyond the cruise set (derive_repertoire();
  // PathPlanner passes the hull's); none by default.
  LatticePlanner(const ompl::base::SpaceInformationPtr& si, const PlannerConfig& config, double turning_radius_m,
                 const HullRepertoire& repertoire = {});
  ~LatticePlanner() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  // The map (distance field) changed: the obstacle-aware heuristic is
  // recomputed on the next solve even for the same goal.
  void map_changed();
  // The predicted vessels the next solves also keep out of, at the time the
  // hull gets there (nullptr: none). Must outlive the solves.
  void set_traffic(const Traffic* traffic) {
    traffic_ = traffic;
    search_.set_traffic(traffic, config_.planning_speed_mps);
  }

  const LatticeSolveReport& last_report() const { return report_; }
  const MotionPrimitiveSet& primitives() const { return primitives_; }
  // The heuristic h of the search for `goal` at `pose` (for tests): prepares
  // the obstacle-aware part for that goal first.
  double heuristic(const Pose2& pose, const PlanGoal& goal);

 private:
  // Fills report_ and returns false when the request cannot be planned.
  // The start against `start_checker` (the escape's, or the planner's own),
  // the goal against the planner's own.
  bool check_request(const Pose2& start, const PlanGoal& goal, const GridCollisionChecker& start_checker);
  bool read_goal(PlanGoal& goal);
  ompl::base::PlannerStatus finish(bool add_path);
  void free_data_states() const;

  PlannerConfig config_;
  double radius_m_;
  const GridCollisionChecker& checker_;
  MotionPrimitiveSet primitives_;
  SearchCost cost_;
  NonholonomicHeuristic nonholonomic_heuristic_;
  ObstacleHeuristic obstacle_heuristic_;
  AnalyticExpansion analytic_;
  HybridAStar search_;
  PathShortcutter shortcutter_;
  LatticeSolveReport report_;
  mutable std::vector<ompl::base::State*> data_states_;  // behind getPlannerData()
  const Traffic* traffic_ = nullptr;
};

}  // namespace tandem::usv
