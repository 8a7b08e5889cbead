// The goal's cruise speed reaches the planned trajectories and the hull: a
// whole mission in one process (tools/mission_runner.hpp) on the paper's
// scenario, with the goal asking for 1.2 m/s and then 1.9 m/s (the planning
// speed: the fastest a trajectory is planned at).
#include "tools/mission_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tandem::runner {
namespace {

const std::string kConfig = std::string(TANDEM_SOURCE_DIR) + "/config";

RunResult sail_at(double cruise_speed_mps) {
  RunnerConfig config = load_runner_config(kConfig, kConfig + "/scenarios/paper.yaml");
  config.obstacles = ObstacleSource::kTruth;  // the UAV's map from ground truth: fast, and the same each run
  config.timeout_s = 120.0;
  config.sim.scenario.goal.cruise_speed_mps = cruise_speed_mps;
  return run_mission(config);
}

// The top surge speed of the first plan (from rest): of its planner's
// (initial) trajectory, or of its optimised one (the optimiser may sail a
// stretch faster where that lowers its cost, within the hull's bounds).
// Later plans start at the speed the hull has then.
double first_plan_top_speed_mps(const report::MissionLog& log, bool optimised) {
  double top = 0.0;
  for (const auto& plan : log.plans) {
    if (plan.plan_id != log.plans.front().plan_id || plan.optimised != optimised) continue;
    for (const auto& p : plan.points) top = std::max(top, p.u_mps);
  }
  return top;
}

// The speed the hull holds most of the way: the 80th percentile of its
// speed over ground (the rest accelerates, turns or stops at the goal).
double held_speed_mps(const report::MissionLog& log) {
  std::vector<double> speeds;
  for (const auto& s : log.vessel) speeds.push_back(std::hypot(s.u_mps, s.v_mps));
  if (speeds.empty()) return 0.0;
  const auto at = speeds.begin() + static_cast<std::ptrdiff_t>(0.8 * static_cast<double>(speeds.size()));
  std::nth_element(speeds.begin(), at, speeds.end());
  return *at;
}

class CruiseSpeed : public ::testing::TestWithParam<double> {};

TEST_P(CruiseSpeed, IsPlannedAndSailed) {
  const double asked_mps = GetParam();
  const RunResult r = sail_at(asked_mps);
  ASSERT_TRUE(r.arrived) << "final state " << r.final_state;
  EXPECT_FALSE(r.collided);
  ASSERT_FALSE(r.log.plans.empty());
  EXPECT_NEAR(first_plan_top_speed_mps(r.log, false), asked_mps, 0.03) << "the initial trajectory's top speed";
  EXPECT_LT(first_plan_top_speed_mps(r.log, true), asked_mps + 0.35) << "the optimised trajectory's top speed";
  EXPECT_NEAR(held_speed_mps(r.log), asked_mps, 0.1) << "the speed the hull held";
}

INSTANTIATE_TEST_SUITE_P(Goal, CruiseSpeed, ::testing::Values(1.2, 1.9),
                         [](const ::testing::TestParamInfo<double>& param) {
                           return param.param < 1.5 ? std::string("At1_2mps") : std::string("At1_9mps");
                         });

}  // namespace
}  // namespace tandem::runner
