// Tandem's map and goals in OMPL's terms, so that the lattice planner and
// OMPL's own planners solve exactly the same problem: the same state space
// (Dubins or Reeds-Shepp at the hull's turning radius, bounded by the map),
// the same validity checker (the grid), the same goal region and the same
// objective (path length).
#pragma once

#include <ompl/base/Goal.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/RandomNumbers.h>

#include "usv_node/planning/collision_checker.hpp"
#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

// SE(2) states of OMPL <-> poses. OMPL's yaw is Tandem's psi (both measured
// from x towards y), so no conversion is needed beyond the layout.
void to_state(const Pose2& pose, ompl::base::State* state);
Pose2 to_pose(const ompl::base::State* state);

// The grid behind OMPL's validity interface: isValid() is
// GridCollisionChecker::valid(), clearance() its clearance (distance - radius).
class GridValidityChecker : public ompl::base::StateValidityChecker {
 public:
  GridValidityChecker(const ompl::base::SpaceInformationPtr& si, const GridCollisionChecker& checker);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;
  const GridCollisionChecker& collision_checker() const { return checker_; }

 private:
  GridCollisionChecker checker_;
};

// The goal of a PlanGoal as an OMPL goal region. distanceGoal() is the
// distance to the goal position, the threshold its tolerance (so OMPL's
// cost-to-go heuristic, distance - threshold, is admissible); with a fixed
// heading a state must also be within the heading tolerance. Sampling
// (for RRTConnect, BIT*, goal biasing) is uniform over the disc and over the
// allowed headings, from OMPL's seeded RNG. maxSampleCount() is finite:
// planners that draw goal states through PlannerInputStates take at most
// that many (BIT* takes them all at setup and runs out of memory on an
// unbounded count).
class PoseGoalRegion : public ompl::base::GoalSampleableRegion {
 public:
  static constexpr unsigned int kDefaultMaxSamples = 100;
  PoseGoalRegion(const ompl::base::SpaceInformationPtr& si, const PlanGoal& goal,
                 unsigned int max_samples = kDefaultMaxSamples);
  const PlanGoal& goal() const { return goal_; }

  double distanceGoal(const ompl::base::State* state) const override;
  bool isSatisfied(const ompl::base::State* state) const override;
  bool isSatisfied(const ompl::base::State* state, double* distance) const override;
  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override;

 private:
  PlanGoal goal_;
  unsigned int max_samples_;
  mutable ompl::RNG rng_;
};

// OMPL's path-length objective with rejection sampling as its informed
// sampler: OMPL's direct (ellipse) sampler needs a finite set of goal states,
// and a goal disc is not one. Its cost-to-go is OMPL's goal-region one.
class PathLengthObjective : public ompl::base::PathLengthOptimizationObjective {
 public:
  explicit PathLengthObjective(const ompl::base::SpaceInformationPtr& si);
  ompl::base::InformedSamplerPtr allocInformedStateSampler(const ompl::base::ProblemDefinitionPtr& problem,
                                                           unsigned int max_calls) const override;
};

// The space information of a planning problem on `checker`'s map: a Dubins
// space (RobustDubinsStateSpace, dubins_curve.hpp) or OMPL's Reeds-Shepp
// space of the turning radius, bounded by the map, the
// GridValidityChecker, OMPL's Dubins / Reeds-Shepp motion validator checking
// states every check_resolution_m metres along a motion. Set up, ready to use.
ompl::base::SpaceInformationPtr make_space_information(const GridCollisionChecker& checker, MotionModelKind kind,
                                                       double turning_radius_m, double check_resolution_m);

// The collision checker behind a space information made above; throws
// std::invalid_argument when its validity checker is not a GridValidityChecker.
const GridCollisionChecker& collision_checker_of(const ompl::base::SpaceInformation& si);

}  // namespace tandem::usv
