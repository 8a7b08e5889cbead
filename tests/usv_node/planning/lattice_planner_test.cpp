// The lattice planner is an OMPL planner: it solves the same
// ProblemDefinition as OMPL's own planners, on the same space, validity
// checker and goal.
#include "usv_node/planning/lattice_planner.hpp"

#include <gtest/gtest.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "planning_test_support.hpp"
#include "usv_node/planning/hull_turning.hpp"
#include "usv_node/planning/ompl_bridge.hpp"

namespace tandem::usv {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Problem {
  test::ScenarioMap map{"paper"};
  PlannerConfig config;
  double radius = tightest_steady_turn(core::OtterModel(), config.planning_speed_mps, config.turn).radius_m();
  GridCollisionChecker checker{map.field, config.footprint.inflation_radius_m(), config.collision_min_step_m};
  ob::SpaceInformationPtr si = make_space_information(checker, config.motion_model, radius, 0.1);

  ob::ProblemDefinitionPtr problem(const ob::GoalPtr& goal = nullptr) const {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    const PlanRequest r = map.request();
    ob::State* start = si->allocState();
    to_state(r.start, start);
    pdef->addStartState(start);
    si->freeState(start);
    pdef->setGoal(goal ? goal : std::make_shared<PoseGoalRegion>(si, r.goal));
    pdef->setOptimizationObjective(std::make_shared<PathLengthObjective>(si));
    return pdef;
  }
};

// Every state valid and every motion between states valid (OMPL's check),
// and the last state in the goal.
void expect_valid_solution(const ob::ProblemDefinitionPtr& pdef) {
  ASSERT_TRUE(pdef->hasExactSolution());
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  ASSERT_GE(path->getStateCount(), 2u);
  EXPECT_TRUE(path->check());
  EXPECT_TRUE(pdef->getGoal()->isSatisfied(path->getStates().back()));
}

TEST(LatticePlanner, SolvesTheSameProblemDefinitionAsOmplsPlanners) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(42);
  Problem p;
  auto pdef = p.problem();
  LatticePlanner lattice(p.si, p.config, p.radius);
  lattice.setProblemDefinition(pdef);
  EXPECT_EQ(lattice.solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::EXACT_SOLUTION);
  expect_valid_solution(pdef);
  const double lattice_length = pdef->getSolutionPath()->length();
  EXPECT_EQ(lattice.last_report().status, PlanStatus::kSuccess);
  // OMPL's length of the geometric path is the arc length of the lattice path.
  EXPECT_NEAR(lattice_length, lattice.last_report().path.length_m(), 0.05);

  pdef->clearSolutionPaths();
  og::RRTConnect rrt_connect(p.si);
  rrt_connect.setProblemDefinition(pdef);
  EXPECT_EQ(rrt_connect.solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::EXACT_SOLUTION);
  expect_valid_solution(pdef);

  pdef->clearSolutionPaths();
  og::RRTstar rrt_star(p.si);
  rrt_star.setProblemDefinition(pdef);
  rrt_star.solve(ob::timedPlannerTerminationCondition(2.0));
  expect_valid_solution(pdef);
  std::cout << "[ ompl ] lattice " << lattice_length << " m, RRT* after 2 s " << pdef->getSolutionPath()->length()
            << " m\n";
}

TEST(LatticePlanner, AcceptsOmplsGoalState) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Problem p;
  auto goal = std::make_shared<ob::GoalState>(p.si);
  ob::State* g = p.si->allocState();
  to_state(Pose2{70.0, 52.0, 0.5}, g);
  goal->setState(g);
  goal->setThreshold(0.5);
  p.si->freeState(g);
  auto pdef = p.problem(goal);
  LatticePlanner lattice(p.si, p.config, p.radius);
  lattice.setProblemDefinition(pdef);
  EXPECT_EQ(lattice.solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::EXACT_SOLUTION);
  expect_valid_solution(pdef);
  const Pose2 end = lattice.last_report().path.end();
  EXPECT_LT(distance_m(end, Pose2{70.0, 52.0, 0.5}), 0.5);
  EXPECT_LT(std::abs(wrap_angle(end.psi_rad - 0.5)), 0.5 / p.radius + 1e-6);
}

TEST(LatticePlanner, ReportsBadRequestsInOmplsTerms) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  Problem p;
  LatticePlanner lattice(p.si, p.config, p.radius);
  {
    auto pdef = p.problem();
    ob::State* s = p.si->allocState();
    to_state(Pose2{38.0, 50.0, 0.0}, s);  // inside the first block
    pdef->clearStartStates();
    pdef->addStartState(s);
    p.si->freeState(s);
    lattice.setProblemDefinition(pdef);
    EXPECT_EQ(lattice.solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::INVALID_START);
    EXPECT_EQ(lattice.last_report().status, PlanStatus::kStartInCollision);
  }
  {
    PlanGoal goal = p.map.request().goal;
    goal.pose.x_m = 250.0;
    auto pdef = p.problem(std::make_shared<PoseGoalRegion>(p.si, goal));
    lattice.setProblemDefinition(pdef);
    EXPECT_EQ(lattice.solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::INVALID_GOAL);
    EXPECT_EQ(lattice.last_report().status, PlanStatus::kGoalOutsideMap);
  }
  {
    auto pdef = p.problem(std::make_shared<ob::GoalStates>(p.si));
    lattice.setProblemDefinition(pdef);
    EXPECT_EQ(lattice.solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
    EXPECT_EQ(lattice.last_report().status, PlanStatus::kInvalidRequest);
  }
}

TEST(LatticePlanner, ChecksTheSpaceMatchesItsMotionModel) {
  Problem p;
  EXPECT_THROW(LatticePlanner(p.si, p.config, p.radius * 1.1), std::invalid_argument);
  PlannerConfig rs = p.config;
  rs.motion_model = MotionModelKind::kReedsShepp;
  EXPECT_THROW(LatticePlanner(p.si, rs, p.radius), std::invalid_argument);
  auto rs_si = make_space_information(p.checker, MotionModelKind::kReedsShepp, p.radius, 0.1);
  EXPECT_NO_THROW(LatticePlanner(rs_si, rs, p.radius));
}

}  // namespace
}  // namespace tandem::usv
