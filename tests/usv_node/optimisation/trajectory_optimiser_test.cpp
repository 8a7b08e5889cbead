#include "usv_node/optimisation/trajectory_optimiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "shared/core/config_reader.hpp"
#include "tests/usv_node/planning/planning_test_support.hpp"

namespace tandem::usv {
namespace {

core::HullState start_state(const Trajectory& x_ref) {
  const TrajectoryPoint& p = x_ref.front();
  core::HullState x;
  x << p.x_m, p.y_m, p.psi_rad, p.u_mps, p.v_mps, p.r_radps;
  return x;
}

// One planned X_ref per scenario, planned once for the whole test binary.
struct Planned {
  std::unique_ptr<test::ScenarioMap> map;
  PlannerConfig planner_config;
  PlanResult plan;
};

const Planned& planned(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Planned>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    auto p = std::make_unique<Planned>();
    p->map = std::make_unique<test::ScenarioMap>(name);
    PathPlanner planner(p->map->field, core::OtterModel(), p->planner_config);
    PlanRequest request = p->map->request();
    request.time_budget_s = 2.0;
    p->plan = planner.plan(request);
    it = cache.emplace(name, std::move(p)).first;
  }
  return *it->second;
}

// A short open-water X_ref: the planner's trajectory over 20 m.
class Short : public ::testing::Test {
 protected:
  Short() : water(60.0, 40.0), planner(water.field, model, PlannerConfig{}) {
    PlanRequest r;
    r.start = {10.0, 20.0, 0.0};
    r.goal.pose = {25.0, 24.0, 0.0};
    plan = planner.plan(r);
  }
  core::OtterModel model;
  test::OpenWater water;
  PathPlanner planner;
  PlanResult plan;
};

TEST_F(Short, AdjointGradientMatchesFiniteDifferences) {
  ASSERT_TRUE(plan.ok()) << plan.reason;
  // Keep 120 samples (6 s); add an obstacle near the path so the clearance penalty is active.
  Trajectory x_ref(plan.trajectory.begin(),
                   plan.trajectory.begin() + std::min<std::size_t>(120, plan.trajectory.size()));
  water.add_box(14.0, 15.0, 18.0, 19.0);
  for (int block : {1, 3}) {
    OptimiserConfig config;
    config.control_block_steps = block;
    config.clearance_penalty_weight = 50.0;
    TrajectoryOptimiser opt(model, config);
    const core::HullState x0 = start_state(x_ref);
    // Thrust corrections large enough that the speed, terminal and
    // clearance penalties and the thrust clip are all exercised.
    Eigen::VectorXd t(opt.variable_count(x_ref));
    for (Eigen::Index i = 0; i < t.size(); ++i) t[i] = 40.0 * std::sin(0.37 * i) + 20.0;
    const double inflation = 3.0;
    Eigen::VectorXd g;
    const double f = opt.objective(x_ref, x0, &water.field, inflation, t, &g);
    ASSERT_TRUE(std::isfinite(f));
    ASSERT_EQ(g.size(), t.size());
    double max_err = 0.0;
    const double h = 1e-4;
    for (Eigen::Index j = 0; j < t.size(); j += 7) {
      Eigen::VectorXd tp = t, tm = t;
      tp[j] += h;
      tm[j] -= h;
      const double fd = (opt.objective(x_ref, x0, &water.field, inflation, tp, nullptr) -
                         opt.objective(x_ref, x0, &water.field, inflation, tm, nullptr)) /
                        (2.0 * h);
      const double err = std::abs(fd - g[j]) / std::max(1.0, std::abs(fd));
      max_err = std::max(max_err, err);
      EXPECT_LT(err, 1e-4) << "variable " << j << ": adjoint " << g[j] << " fd " << fd;
    }
    std::cout << "block " << block << ": max relative gradient error " << max_err << "\n";
  }
}

TEST_F(Short, OptimisesInOpenWater) {
  ASSERT_TRUE(plan.ok()) << plan.reason;
  TrajectoryOptimiser opt(model, OptimiserConfig{});
  const OptimiserResult r = opt.optimise(plan.trajectory, start_state(plan.trajectory), &water.field, 1.54);
  std::cout << to_string(r.status) << ": " << r.reason << " cost " << r.cost_reference << " -> " << r.cost_optimised
            << " in " << r.solve_time_s << " s\n";
  EXPECT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(r.feasibility.feasible);
  EXPECT_LT(r.cost_optimised, r.cost_reference);
}

TEST(TrajectoryOptimiser, RejectsBadInput) {
  core::OtterModel model;
  TrajectoryOptimiser opt(model, OptimiserConfig{});
  Trajectory one(1);
  const OptimiserResult r = opt.optimise(one, core::HullState::Zero(), nullptr, 1.0);
  EXPECT_EQ(r.status, OptimiserStatus::kInvalidInput);
  EXPECT_FALSE(r.reason.empty());
  Trajectory uneven(3);
  uneven[1].t_s = 0.05;
  uneven[2].t_s = 0.2;
  EXPECT_EQ(opt.optimise(uneven, core::HullState::Zero(), nullptr, 1.0).status, OptimiserStatus::kInvalidInput);
  OptimiserConfig bad;
  bad.control_block_steps = 0;
  EXPECT_THROW(TrajectoryOptimiser(model, bad), std::invalid_argument);
}

TEST(TrajectoryOptimiser, ReadsConfig) {
  auto reader = core::ConfigReader::from_string(
      "optimisation:\n  w_state: [1, 2, 3, 4, 5, 6]\n  control_block_steps: 2\n  algorithm: subplex\n  max_time_s: "
      "0.1\n",
      "test");
  auto section = reader.section("optimisation");
  OptimiserConfig c;
  read_optimiser_config(section, c);
  reader.finish();
  EXPECT_EQ(c.w_state[5], 6.0);
  EXPECT_EQ(c.control_block_steps, 2);
  EXPECT_EQ(c.algorithm, OptimiserAlgorithm::kSubplex);
  EXPECT_EQ(c.max_time_s, 0.1);
  auto bad = core::ConfigReader::from_string("optimisation:\n  w_state: [1, 2]\n", "test");
  auto bad_section = bad.section("optimisation");
  EXPECT_THROW(read_optimiser_config(bad_section, c), core::ConfigError);
}

TEST(TrajectoryOptimiser, EvaluationLimitReturnsTheBestFeasibleTrajectoryAndSaysSo) {
  const Planned& p = planned("paper");
  ASSERT_TRUE(p.plan.ok()) << p.plan.reason;
  core::OtterModel model;
  OptimiserConfig config;
  config.max_evaluations = 3;
  config.max_penalty_rounds = 1;
  TrajectoryOptimiser opt(model, config);
  const Trajectory& x_ref = p.plan.trajectory;
  const double inflation = p.planner_config.footprint.inflation_radius_m();
  const OptimiserResult r = opt.optimise(x_ref, start_state(x_ref), &p.map->field, inflation);
  EXPECT_EQ(r.status, OptimiserStatus::kStoppedEarly) << r.reason;
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.feasibility.feasible);
  EXPECT_LE(r.cost_optimised, r.cost_reference);
  EXPECT_NE(r.reason.find("MAXEVAL"), std::string::npos) << r.reason;
}

TEST(TrajectoryOptimiser, ReportsInfeasibleWhenAnObstacleSitsOnTheReference) {
  // An X_ref straight through a block: no trajectory near it keeps the
  // clearance, and the result says so instead of passing as a plan.
  core::OtterModel model;
  test::OpenWater water(60.0, 40.0);
  PathPlanner planner(water.field, model, PlannerConfig{});
  PlanRequest request;
  request.start = {5.0, 20.0, 0.0};
  request.goal.pose = {45.0, 20.0, 0.0};
  const PlanResult plan = planner.plan(request);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  water.add_box(20.0, 30.0, 15.0, 25.0);
  TrajectoryOptimiser opt(model, OptimiserConfig{});
  const OptimiserResult r = opt.optimise(plan.trajectory, start_state(plan.trajectory), &water.field, 1.5);
  EXPECT_EQ(r.status, OptimiserStatus::kInfeasible) << r.reason;
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.feasibility.feasible);
  EXPECT_LT(r.feasibility.min_clearance_m, 1.5);
  EXPECT_NE(r.reason.find("no feasible"), std::string::npos) << r.reason;
}

// A vessel overtaken slowly beside the route: at the reference's middle it
// is 2.3 m abeam, inside its 2.5 m keep-out. The map has no obstacle; the
// optimised trajectory keeps out of the vessel's keep-out at every sample's
// time, which the reference and the trajectory optimised without the
// traffic do not.
TEST(TrajectoryOptimiser, KeepsOutOfAVesselsPredictedKeepOut) {
  core::OtterModel model;
  test::OpenWater water(60.0, 40.0);
  PathPlanner planner(water.field, model, PlannerConfig{});
  PlanRequest request;
  request.start = {5.0, 20.0, 0.0};
  request.goal.pose = {45.0, 20.0, 0.0};
  const PlanResult plan = planner.plan(request);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const Trajectory& x_ref = plan.trajectory;
  const TrajectoryPoint& mid = x_ref[x_ref.size() / 2];
  TrafficConfig traffic_config;
  traffic_config.margin_m = 1.0;
  traffic_config.sigmas = 0.0;
  Traffic traffic(traffic_config, /*hull_radius_m=*/1.0);
  PredictedVessel vessel;
  vessel.radius_m = 0.5;  // keep-out 0.5 + 1 + 1 = 2.5 m
  vessel.velocity_mps = {0.2, 0.0};
  vessel.position_m = Eigen::Vector2d(mid.x_m, mid.y_m + 2.3) - mid.t_s * vessel.velocity_mps;
  traffic.set({vessel});
  const auto min_margin = [&](const Trajectory& t) {
    double m = std::numeric_limits<double>::infinity();
    for (const TrajectoryPoint& q : t) m = std::min(m, traffic.margin_m({q.x_m, q.y_m}, q.t_s - t.front().t_s));
    return m;
  };
  ASSERT_LT(min_margin(x_ref), -0.1);

  TrajectoryOptimiser blind(model, OptimiserConfig{});
  const OptimiserResult without = blind.optimise(x_ref, start_state(x_ref), &water.field, 1.5);
  ASSERT_TRUE(without.ok()) << without.reason;
  EXPECT_LT(min_margin(without.trajectory), -0.1) << "nothing moved it off the vessel";

  TrajectoryOptimiser opt(model, OptimiserConfig{});
  opt.set_traffic(&traffic);
  EXPECT_FALSE(opt.check(x_ref, x_ref, start_state(x_ref), &water.field, 1.5).feasible);
  const OptimiserResult r = opt.optimise(x_ref, start_state(x_ref), &water.field, 1.5);
  std::cout << r.reason << "; margin to the vessel " << min_margin(x_ref) << " m -> " << min_margin(r.trajectory)
            << " m\n";
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_GE(r.feasibility.min_traffic_margin_m, 0.0);
  EXPECT_GE(min_margin(r.trajectory), 0.0);
  // It gave way to port, away from the vessel (on the starboard side).
  const TrajectoryPoint& beside = r.trajectory[x_ref.size() / 2];
  EXPECT_LT(beside.y_m, mid.y_m - 0.1);
}

class EveryScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryScenario, LowersCostAndIsFeasible) {
  const Planned& p = planned(GetParam());
  ASSERT_TRUE(p.plan.ok()) << p.plan.reason;
  ASSERT_GE(p.plan.trajectory.size(), 2u);
  core::OtterModel model;
  OptimiserConfig config;
  config.max_time_s = 5.0;
  TrajectoryOptimiser opt(model, config);
  const Trajectory& x_ref = p.plan.trajectory;
  const double inflation = p.planner_config.footprint.inflation_radius_m();
  const OptimiserResult r = opt.optimise(x_ref, start_state(x_ref), &p.map->field, inflation);
  std::cout << GetParam() << ": " << x_ref.size() << " samples, " << to_string(r.status) << " (" << r.reason
            << "), cost " << r.cost_reference << " -> " << r.cost_optimised << ", " << r.solve_time_s * 1e3
            << " ms, min clearance " << r.feasibility.min_clearance_m << " m, terminal "
            << r.feasibility.terminal_position_error_m << " m\n";
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(r.cost_optimised, r.cost_reference);
  // Feasibility, checked independently here: re-simulate the controls.
  ASSERT_EQ(r.trajectory.size(), x_ref.size());
  core::HullState x = start_state(x_ref);
  const double dt = x_ref[1].t_s - x_ref[0].t_s;
  double max_err = 0.0;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const TrajectoryPoint& q = r.trajectory[i];
    max_err = std::max(max_err, std::hypot(q.x_m - x[0], q.y_m - x[1]));
    const core::PropellerThrusts t = model.thrusts_from_tau({q.tau_u_n, q.tau_r_nm});
    EXPECT_LE(t.port_n, model.max_thrust_n() + 1e-6);
    EXPECT_GE(t.port_n, model.min_thrust_n() - 1e-6);
    EXPECT_LE(t.starboard_n, model.max_thrust_n() + 1e-6);
    EXPECT_GE(t.starboard_n, model.min_thrust_n() - 1e-6);
    if (i > 0) {
      EXPECT_GE(p.map->field.distance(q.x_m, q.y_m), inflation) << "sample " << i;
      EXPECT_LE(q.u_mps, config.max_surge_speed_mps);
      EXPECT_GE(q.u_mps, config.min_surge_speed_mps);
      EXPECT_LE(std::abs(q.r_radps), config.max_yaw_rate_radps);
    }
    x = model.step(x, {q.tau_u_n, q.tau_r_nm}, dt);
  }
  EXPECT_LE(max_err, 0.01);
  EXPECT_LE(std::hypot(r.trajectory.back().x_m - x_ref.back().x_m, r.trajectory.back().y_m - x_ref.back().y_m),
            config.terminal_position_tolerance_m);
}

const char* const kScenarios[] = {"paper",          "paper_long", "sparse_blocks",    "dense_blocks",
                                  "narrow_channel", "harbour",    "crossing_vessels", "random"};
INSTANTIATE_TEST_SUITE_P(Scenarios, EveryScenario, ::testing::ValuesIn(kScenarios));

}  // namespace
}  // namespace tandem::usv
