#include "usv_node/planning/ompl_bridge.hpp"

#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "usv_node/planning/dubins_curve.hpp"

namespace tandem::usv {

namespace ob = ompl::base;

void to_state(const Pose2& pose, ob::State* state) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(pose.x_m, pose.y_m);
  s->setYaw(wrap_angle(pose.psi_rad));
}

Pose2 to_pose(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return Pose2{s->getX(), s->getY(), s->getYaw()};
}

GridValidityChecker::GridValidityChecker(const ob::SpaceInformationPtr& si, const GridCollisionChecker& checker)
    : ob::StateValidityChecker(si), checker_(checker) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool GridValidityChecker::isValid(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return checker_.valid(s->getX(), s->getY());
}

double GridValidityChecker::clearance(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return checker_.clearance(s->getX(), s->getY());
}

PoseGoalRegion::PoseGoalRegion(const ob::SpaceInformationPtr& si, const PlanGoal& goal, unsigned int max_samples)
    : ob::GoalSampleableRegion(si), goal_(goal), max_samples_(max_samples) {
  setThreshold(goal.tolerance_m);
}

double PoseGoalRegion::distanceGoal(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return std::hypot(s->getX() - goal_.pose.x_m, s->getY() - goal_.pose.y_m);
}

bool PoseGoalRegion::isSatisfied(const ob::State* state) const { return isSatisfied(state, nullptr); }

bool PoseGoalRegion::isSatisfied(const ob::State* state, double* distance) const {
  const double d = distanceGoal(state);
  if (distance) *distance = d;
  if (d > threshold_) return false;
  if (goal_.heading_free) return true;
  const double yaw = state->as<ob::SE2StateSpace::StateType>()->getYaw();
  return std::abs(wrap_angle(yaw - goal_.pose.psi_rad)) <= goal_.heading_tolerance_rad;
}

void PoseGoalRegion::sampleGoal(ob::State* state) const {
  const double r = goal_.tolerance_m * std::sqrt(rng_.uniform01());
  const double a = rng_.uniformReal(-kPi, kPi);
  Pose2 p;
  p.x_m = goal_.pose.x_m + r * std::cos(a);
  p.y_m = goal_.pose.y_m + r * std::sin(a);
  p.psi_rad = goal_.heading_free
                  ? rng_.uniformReal(-kPi, kPi)
                  : goal_.pose.psi_rad + rng_.uniformReal(-goal_.heading_tolerance_rad, goal_.heading_tolerance_rad);
  to_state(p, state);
}

unsigned int PoseGoalRegion::maxSampleCount() const { return max_samples_; }

PathLengthObjective::PathLengthObjective(const ob::SpaceInformationPtr& si) : ob::PathLengthOptimizationObjective(si) {
  setCostToGoHeuristic(&ob::goalRegionCostToGo);
}

ob::InformedSamplerPtr PathLengthObjective::allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                                      unsigned int max_calls) const {
  return std::make_shared<ob::RejectionInfSampler>(problem, max_calls);
}

ob::SpaceInformationPtr make_space_information(const GridCollisionChecker& checker, MotionModelKind kind,
                                               double turning_radius_m, double check_resolution_m) {
  if (!(turning_radius_m > 0.0) || !(check_resolution_m > 0.0)) {
    throw std::invalid_argument("make_space_information: radius and resolution must be positive");
  }
  std::shared_ptr<ob::SE2StateSpace> space;
  if (kind == MotionModelKind::kDubins) {
    space = std::make_shared<RobustDubinsStateSpace>(turning_radius_m);
  } else {
    space = std::make_shared<ob::ReedsSheppStateSpace>(turning_radius_m);
  }
  const core::GridGeometry& g = checker.geometry();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin_x_m);
  bounds.setHigh(0, g.origin_x_m + g.size_x * g.resolution_m);
  bounds.setLow(1, g.origin_y_m);
  bounds.setHigh(1, g.origin_y_m + g.size_y * g.resolution_m);
  space->setBounds(bounds);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<GridValidityChecker>(si, checker));
  if (kind == MotionModelKind::kDubins) {
    si->setMotionValidator(std::make_shared<ob::DubinsMotionValidator>(si));
  } else {
    si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));
  }
  space->setup();
  si->setStateValidityCheckingResolution(check_resolution_m / space->getMaximumExtent());
  si->setup();
  return si;
}

const GridCollisionChecker& collision_checker_of(const ob::SpaceInformation& si) {
  const auto* checker = dynamic_cast<const GridValidityChecker*>(si.getStateValidityChecker().get());
  if (!checker) {
    throw std::invalid_argument("the space information's validity checker is not a GridValidityChecker");
  }
  return checker->collision_checker();
}

}  // namespace tandem::usv
