// The non-holonomic half of the search heuristic: the length of the
// shortest curvature-bounded path to the goal, obstacles ignored (a lower
// bound on any real path, since every penalty of the cost is >= 0).
//
//  - Goal with a heading, Dubins or Reeds-Shepp: the exact curve length
//    from the pose to the goal pose (dubins_curve.hpp; OMPL's Reeds-Shepp).
//  - Heading-free goal, Dubins: the shortest ahead-only path from the pose
//    to a point with free final heading is an arc then a straight line (CS)
//    when the point lies outside both turning circles of the pose (Bui,
//    Soueres, Boissonnat, Laumond 1994); that length L(q) changes by at most
//    |dq| while q stays outside the circles, so for a goal disc of radius
//    tol that lies outside both circles, L(goal) - tol bounds the path to
//    any point of the disc. When the disc reaches into a turning circle the
//    bound falls back to the straight-line distance minus tol.
//  - Heading-free goal, Reeds-Shepp: straight-line distance minus tol.
//
// Each value is computed once per search node (the search keeps it with the
// node); the curve lengths come from closed forms (about a microsecond), so
// no lookup table is needed, and a table would round the relative pose and
// could overestimate.
#pragma once

#include <ompl/base/StateSpace.h>

#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

// The arc-then-straight (CS) curve from a pose to a point, ahead only: the
// first arc to starboard (side +1) or to port (side -1).
struct PointCurve {
  bool exists = false;  // false when the point is inside that side's turning circle
  double length_m = 0.0;
  double final_heading_rad = 0.0;
};
PointCurve cs_curve_to_point(const Pose2& from, double x_m, double y_m, double radius_m, int side);

class NonholonomicHeuristic {
 public:
  // `space` is the Dubins or Reeds-Shepp space of the problem (its turning
  // radius must be radius_m).
  NonholonomicHeuristic(ompl::base::StateSpacePtr space, MotionModelKind kind, double radius_m);
  ~NonholonomicHeuristic();
  NonholonomicHeuristic(const NonholonomicHeuristic&) = delete;
  NonholonomicHeuristic& operator=(const NonholonomicHeuristic&) = delete;

  void set_goal(const PlanGoal& goal);
  // Lower bound on the length of a path from `pose` to the goal region.
  double cost_to_go(const Pose2& pose) const;
  // The shortest curve length between two poses (Dubins or Reeds-Shepp).
  double curve_length(const Pose2& from, const Pose2& to) const;

 private:
  double heading_free_bound(const Pose2& pose) const;

  ompl::base::StateSpacePtr space_;
  MotionModelKind kind_;
  double radius_m_;
  PlanGoal goal_;
  ompl::base::State* from_;  // scratch states, allocated once
  ompl::base::State* to_;
};

}  // namespace tandem::usv
