// The analytic expansion of the paper's algorithm 1: from a search node, the
// shortest Dubins (or Reeds-Shepp) curve to the goal, collision-checked;
// when it is free the search is over.
//
// A goal with a heading has one curve. A heading-free goal has one per
// final heading, so several are tried, shortest first: the headings of the
// two shortest arc-then-straight curves to the goal point (the shortest
// curves to a point with free heading), the bearing from the node to the
// goal, and SearchConfig::goal_heading_candidates evenly spaced headings.
#pragma once

#include <ompl/base/StateSpace.h>

#include <vector>

#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/path.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/search_cost.hpp"

namespace tandem::usv {

// The shortest Dubins (dubins_curve.hpp) or Reeds-Shepp (OMPL's words)
// curve between two poses as path segments. For Reeds-Shepp `space` must be
// OMPL's ReedsSheppStateSpace of radius radius_m (and the scratch states
// its states); for Dubins they are not used.
Path shortest_curve(const ompl::base::StateSpace& space, MotionModelKind kind, double radius_m, const Pose2& from,
                    const Pose2& to, ompl::base::State* scratch_from, ompl::base::State* scratch_to);

class AnalyticExpansion {
 public:
  AnalyticExpansion(ompl::base::StateSpacePtr space, MotionModelKind kind, double radius_m, const SearchConfig& config);
  ~AnalyticExpansion();
  AnalyticExpansion(const AnalyticExpansion&) = delete;
  AnalyticExpansion& operator=(const AnalyticExpansion&) = delete;

  // Tries to reach the goal from `from`. On success `curve` holds the
  // collision-free curve and `cost` its SearchCost (the motion before it
  // given by `before`); returns false when no candidate is free.
  bool connect(const Pose2& from, const MotionHistory& before, const PlanGoal& goal,
               const GridCollisionChecker& checker, const SearchCost& cost_model, Path& curve, double& cost);

 private:
  struct Candidate {
    double length_m;
    double heading_rad;
  };
  void collect_candidates(const Pose2& from, const PlanGoal& goal);

  ompl::base::StateSpacePtr space_;
  MotionModelKind kind_;
  double radius_m_;
  SearchConfig config_;
  std::vector<Candidate> candidates_;  // reused between attempts
  ompl::base::State* from_;
  ompl::base::State* to_;
};

}  // namespace tandem::usv
