// The USV side end to end without DDS: obstacle clouds -> map -> plan, in
// every scenario, and a replan when an obstacle appears on the path.
#include "usv_node/planning_worker.hpp"

#include <gtest/gtest.h>

#include "sim/obstacle_oracle.hpp"
#include "sim/scenario.hpp"

namespace tandem::usv {
namespace {

const char* kScenarios[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                            "narrow_channel", "harbour",    "crossing_vessels", "random"};

PlanningWorkerConfig config_for(const sim::Scenario& s) {
  PlanningWorkerConfig c;
  c.area = {s.world.area.x_min_m, s.world.area.x_max_m, s.world.area.y_min_m, s.world.area.y_max_m};
  return c;
}

// A cloud of every true obstacle, seen over the whole area at once.
CloudInput whole_area_cloud(const sim::Scenario& s, double t_s) {
  const auto& a = s.world.area;
  const std::vector<Eigen::Vector2d> region{
      {a.x_min_m, a.y_min_m}, {a.x_max_m, a.y_min_m}, {a.x_max_m, a.y_max_m}, {a.x_min_m, a.y_max_m}};
  const sim::OracleCloud oracle = sim::oracle_cloud(s.world.at(t_s), region, 0.2);
  CloudInput c;
  for (const auto& p : oracle.points_m) c.points_m.emplace_back(p.x(), p.y());
  c.observed_region_m = region;
  return c;
}

// The whole area's obstacles, the vessel at the start and the scenario's goal.
void give_whole_map_and_goal(PlanningWorker& worker, const sim::Scenario& s) {
  worker.add_cloud(whole_area_cloud(s, 0.0));
  worker.update_vessel({s.start.x_m, s.start.y_m, s.start.psi_rad}, 0.0);
  PlanGoal goal;
  goal.pose = {s.goal.pose.x_m, s.goal.pose.y_m, s.goal.pose.psi_rad};
  goal.tolerance_m = s.goal.tolerance_m;
  worker.set_goal(1, goal);
}

TEST(PlanningWorker, CloudsBecomeAMapAndAPlanInEveryScenario) {
  const core::OtterModel model;
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
    auto worker = PlanningWorker::synchronous(config_for(s), model);
    worker->add_cloud(whole_area_cloud(s, 0.0));
    worker->update_vessel({s.start.x_m, s.start.y_m, s.start.psi_rad}, 0.0);
    PlanGoal goal;
    goal.pose = {s.goal.pose.x_m, s.goal.pose.y_m, s.goal.pose.psi_rad};
    goal.tolerance_m = s.goal.tolerance_m;
    worker->set_goal(1, goal);
    worker->step();
    const auto plan = worker->take_plan();
    ASSERT_TRUE(plan.has_value());
    ASSERT_TRUE(plan->result.ok()) << plan->result.reason;
    EXPECT_EQ(plan->trigger, "new goal");
    // Clear of the true obstacles (not only of the map) along the whole trajectory.
    const auto truth = s.world.at(0.0);
    double closest = 1e9;
    for (const auto& p : plan->result.trajectory) {
      closest = std::min(closest, truth.distance_to_obstacles(Eigen::Vector2d(p.x_m, p.y_m)));
    }
    EXPECT_GT(closest, 0.54 + 0.5) << "hull half-width plus half the margin";
    const auto& end = plan->result.trajectory.back();
    EXPECT_LT(std::hypot(end.x_m - goal.pose.x_m, end.y_m - goal.pose.y_m), goal.tolerance_m);
    // The update carries the optimised trajectory, feasible on the map, and
    // that is the one to track; it too stays clear of the true obstacles.
    ASSERT_TRUE(plan->optimised.has_value());
    EXPECT_TRUE(plan->has_optimised()) << plan->optimised->reason;
    EXPECT_EQ(&plan->tracked(), &plan->optimised->trajectory);
    EXPECT_TRUE(plan->optimised->feasibility.feasible);
    closest = 1e9;
    for (const auto& p : plan->tracked()) {
      closest = std::min(closest, truth.distance_to_obstacles(Eigen::Vector2d(p.x_m, p.y_m)));
    }
    EXPECT_GT(closest, 0.54 + 0.5) << "optimised: hull half-width plus half the margin";
  }
}

TEST(PlanningWorker, ReplansWhenAskedFromTheVesselsPoseAndFromAPredictedStart) {
  const core::OtterModel model;
  const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  auto worker = PlanningWorker::synchronous(config_for(s), model);
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->update_vessel({s.start.x_m, s.start.y_m, s.start.psi_rad}, 0.0);
  PlanGoal goal;
  goal.pose = {s.goal.pose.x_m, s.goal.pose.y_m, s.goal.pose.psi_rad};
  worker->set_goal(1, goal);
  worker->step();
  const auto first = worker->take_plan();
  ASSERT_TRUE(first && first->result.ok());
  EXPECT_FALSE(std::isfinite(first->start_time_s)) << "from the vessel's pose: at once";
  worker->step();
  EXPECT_FALSE(worker->take_plan().has_value()) << "nothing changed: no plan";
  // A predicted start is where a replan begins ...
  const TrajectoryPoint ahead = first->tracked()[40];
  worker->set_plan_start({{ahead.x_m, ahead.y_m, ahead.psi_rad}, ahead.u_mps, 12.5});
  worker->set_goal(1, goal);  // the same goal again: a new plan
  worker->step();
  const auto second = worker->take_plan();
  ASSERT_TRUE(second && second->result.ok());
  EXPECT_DOUBLE_EQ(second->start_time_s, 12.5);
  EXPECT_NEAR(second->result.trajectory.front().x_m, ahead.x_m, 1e-9);
  EXPECT_NEAR(second->result.trajectory.front().y_m, ahead.y_m, 1e-9);
  // ... but a replan asked for starts from where the hull is.
  worker->update_vessel({s.start.x_m + 1.0, s.start.y_m, s.start.psi_rad}, 0.5);
  worker->request_replan("tracking error");
  worker->step();
  const auto third = worker->take_plan();
  ASSERT_TRUE(third && third->result.ok());
  EXPECT_EQ(third->trigger, "tracking error");
  EXPECT_FALSE(std::isfinite(third->start_time_s));
  EXPECT_NEAR(third->result.trajectory.front().x_m, s.start.x_m + 1.0, 1e-9);
  EXPECT_GT(third->plan_id, second->plan_id);
}

TEST(PlanningWorker, OptimisationCanBeTurnedOff) {
  const core::OtterModel model;
  const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  PlanningWorkerConfig config = config_for(s);
  config.optimise = false;
  auto worker = PlanningWorker::synchronous(config, model);
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->update_vessel({s.start.x_m, s.start.y_m, s.start.psi_rad}, 0.0);
  PlanGoal goal;
  goal.pose = {s.goal.pose.x_m, s.goal.pose.y_m, s.goal.pose.psi_rad};
  worker->set_goal(1, goal);
  worker->step();
  const auto plan = worker->take_plan();
  ASSERT_TRUE(plan && plan->result.ok());
  EXPECT_FALSE(plan->optimised.has_value());
  EXPECT_EQ(&plan->tracked(), &plan->result.trajectory);
}

TEST(PlanningWorker, ReplansWhenAnObstacleAppearsOnThePath) {
  const core::OtterModel model;
  sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/sparse_blocks.yaml");
  auto worker = PlanningWorker::synchronous(config_for(s), model);
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->update_vessel({s.start.x_m, s.start.y_m, s.start.psi_rad}, 0.0);
  PlanGoal goal;
  goal.pose = {s.goal.pose.x_m, s.goal.pose.y_m, 0.0};
  worker->set_goal(1, goal);
  worker->step();
  const auto first = worker->take_plan();
  ASSERT_TRUE(first && first->result.ok());
  // A new block in the middle of the planned path.
  const auto& mid = first->result.trajectory[first->result.trajectory.size() / 2];
  sim::Obstacle block;
  block.footprint_m = sim::box_footprint(Eigen::Vector2d(mid.x_m, mid.y_m), 6, 6, 0.0);
  s.world.obstacles.push_back(block);
  // Two sightings: those cells were seen free before (log-odds below zero).
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->step();
  const auto second = worker->take_plan();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->trigger, "obstacle on path");
  ASSERT_TRUE(second->result.ok()) << second->result.reason;
  EXPECT_GT(second->plan_id, first->plan_id);
  const auto truth = s.world.at(0.0);
  for (const auto& p : second->result.trajectory) {
    ASSERT_GT(truth.distance_to_obstacles(Eigen::Vector2d(p.x_m, p.y_m)), 1.0);
  }
  // Nothing new on the path: no replan.
  worker->add_cloud(whole_area_cloud(s, 0.0));
  worker->step();
  EXPECT_FALSE(worker->take_plan().has_value());
}

// On its own thread the worker hands out a plan's initial trajectory before
// optimising it, then the same plan with the optimised trajectory.
TEST(PlanningWorker, OnItsThreadTheInitialTrajectoryComesBeforeTheOptimisedOne) {
  const core::OtterModel model;
  const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  PlanningWorker worker(config_for(s), model);
  give_whole_map_and_goal(worker, s);
  const auto first = worker.wait_for_plan(std::chrono::milliseconds(5000));
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(first->result.ok()) << first->result.reason;
  EXPECT_TRUE(first->optimisation_pending);
  EXPECT_FALSE(first->optimised.has_value());
  EXPECT_EQ(&first->tracked(), &first->result.trajectory) << "the initial trajectory, to track at once";
  const auto second = worker.wait_for_plan(std::chrono::milliseconds(5000));
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->plan_id, first->plan_id);
  EXPECT_FALSE(second->optimisation_pending);
  EXPECT_TRUE(second->has_optimised());
  EXPECT_EQ(second->result.trajectory.size(), first->result.trajectory.size());
}

// Without initial_first (simulated time) each plan comes out optimised.
TEST(PlanningWorker, WithoutInitialFirstEachPlanComesOptimised) {
  const core::OtterModel model;
  const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  PlanningWorkerConfig config = config_for(s);
  config.initial_first = false;
  PlanningWorker worker(config, model);
  give_whole_map_and_goal(worker, s);
  const auto plan = worker.wait_for_plan(std::chrono::milliseconds(5000));
  ASSERT_TRUE(plan.has_value());
  EXPECT_FALSE(plan->optimisation_pending);
  EXPECT_TRUE(plan->has_optimised());
}

}  // namespace
}  // namespace tandem::usv

namespace tandem::usv {
namespace {

double top_speed(const Trajectory& t) {
  double top = 0.0;
  for (const auto& p : t) top = std::max(top, p.u_mps);
  return top;
}

// Without the UAV the vessel slows down: a speed limit replans the current
// goal at once, from the plan start, and lifting it replans at full speed.
TEST(PlanningWorker, ASpeedLimitReplansSlowerAndLiftingItReplansAtFullSpeed) {
  const core::OtterModel model;
  const sim::Scenario s = sim::load_scenario(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  PlanningWorkerConfig config = config_for(s);
  config.optimise = false;  // the planner's own speed profile
  auto worker = PlanningWorker::synchronous(config, model);
  give_whole_map_and_goal(*worker, s);
  worker->step();
  const auto full = worker->take_plan();
  ASSERT_TRUE(full && full->result.ok());
  EXPECT_GT(top_speed(full->result.trajectory), 1.5);

  worker->set_speed_limit(1.2, "UAV lost");
  worker->step();
  const auto slow = worker->take_plan();
  ASSERT_TRUE(slow && slow->result.ok()) << (slow ? slow->result.reason : "no plan");
  EXPECT_EQ(slow->trigger, "UAV lost");
  EXPECT_LE(top_speed(slow->result.trajectory), 1.2 + 1e-6);
  EXPECT_GT(slow->result.trajectory.back().t_s, full->result.trajectory.back().t_s);

  worker->set_speed_limit(1.2, "again");  // no change: no replan
  worker->step();
  EXPECT_FALSE(worker->take_plan().has_value());

  worker->set_speed_limit(std::numeric_limits<double>::infinity(), "UAV back");
  worker->step();
  const auto back = worker->take_plan();
  ASSERT_TRUE(back && back->result.ok());
  EXPECT_EQ(back->trigger, "UAV back");
  EXPECT_GT(top_speed(back->result.trajectory), 1.5);
}

}  // namespace
}  // namespace tandem::usv
