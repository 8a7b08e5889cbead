// The goal rules between processes: several writers hold goals latched on the
// goal topic, usv_node restarts, and it must never end on an older goal than
// the newest (whichever the network delivers first), must keep a cancel
// across its restart (its state file), and the simulator's scenario goal must
// not stay latched once an operator's newer goal is out.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

// The simulator in real time without its camera (usv_node plans on its own
// range scans at once), publishing the scenario's goal or not.
void configure(const TempConfigDir& config, bool scenario_goal) {
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  // Discovery on a loaded two-core machine can take seconds: gather longer.
  config.edit("usv_node.yaml", "settle_s: 1.0 ", "settle_s: 3.0 ");
  if (!scenario_goal) config.edit("sim_node.yaml", "publish_goal: true", "publish_goal: false");
  config.edit("usv_node.yaml", "wait_for_map_s: 5.0", "wait_for_map_s: 0.0");
}

std::vector<std::string> sim_args(const TempConfigDir& config, const std::string& d) {
  return {built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d};
}

std::vector<std::string> usv_args(const TempConfigDir& config, const std::string& d,
                                  const std::string& state_file = "") {
  std::vector<std::string> a{built_executable("usv_node/usv_node"), "--config", config.path("usv_node.yaml"),
                             "--domain", d};
  if (!state_file.empty()) a.insert(a.end(), {"--state-file", state_file});
  return a;
}

// An operator's goal, latched for `for_s`, stamped `offset_s` from now.
std::vector<std::string> goal_args(const std::string& d, int id, double x, double y, double offset_s, double for_s,
                                   bool cancel = false) {
  std::vector<std::string> a{built_executable("tests/dds_probe"),
                             "send-goal",
                             "--domain",
                             d,
                             "--goal-id",
                             std::to_string(id),
                             "--x",
                             std::to_string(x),
                             "--y",
                             std::to_string(y),
                             "--stamp-offset-s",
                             std::to_string(offset_s),
                             "--for-s",
                             std::to_string(for_s)};
  if (cancel) a.push_back("--cancel");
  return a;
}

bool sent(const ChildProcess& probe) { return wait_for_output(probe, "(sent)", 20s).has_value(); }

class NewestGoalWins : public ::testing::TestWithParam<bool> {};

// Two operators' goals latched, the older (goal 1) and the newer (goal 100),
// and usv_node starting after both: it takes goal 100 and refuses goal 1 as
// older, in either order of the writers.
TEST_P(NewestGoalWins, AStartingUsvNodeTakesTheNewestOfTheLatchedGoals) {
  const bool old_first = GetParam();
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  configure(config, false);
  ChildProcess sim(sim_args(config, d), temp_path("newest_sim.log"));
  std::optional<ChildProcess> old_goal, new_goal;
  const auto start_old = [&] { old_goal.emplace(goal_args(d, 1, 27, 50, -30, 60), temp_path("newest_old.log")); };
  const auto start_new = [&] { new_goal.emplace(goal_args(d, 100, 70, 52, -5, 60), temp_path("newest_new.log")); };
  old_first ? start_old() : start_new();
  old_first ? start_new() : start_old();
  ASSERT_TRUE(sent(*old_goal) && sent(*new_goal)) << old_goal->output() << new_goal->output();
  ChildProcess usv(usv_args(config, d), temp_path("newest_usv.log"));
  const auto plan = wait_for_output(usv, R"(plan [0-9]+ \(new goal\): \w+ - [^\n]*; goal ([0-9]+))", 30s);
  EXPECT_EQ(plan, std::optional<std::string>("100")) << usv.output();
  EXPECT_EQ(usv.stop(10s), std::optional<int>(0));
  const std::string log = usv.output();
  EXPECT_NE(log.find("goal 100: (70.0, 52.0) m, from probe"), std::string::npos) << log;
  EXPECT_EQ(log.find("goal 1: "), std::string::npos) << "the older goal was taken\n" << log;
  EXPECT_NE(log.find("refused goal: not_newer"), std::string::npos) << log;
}

INSTANTIATE_TEST_SUITE_P(WritersInEitherOrder, NewestGoalWins, ::testing::Values(true, false),
                         [](const auto& param_info) {
                           return param_info.param ? "OlderWriterFirst" : "NewerWriterFirst";
                         });

// A cancel stays the last word across usv_node's restart, although its
// writer is gone and an older goal is still latched: the state file keeps
// the cancel (and the plan numbering goes on from it).
TEST(GoalContract, ACancelSurvivesARestartWhileAnOlderGoalIsStillLatched) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  configure(config, false);
  const std::string state_file = temp_path("cancel_state") + ".yaml";
  ChildProcess sim(sim_args(config, d), temp_path("cancel_sim.log"));
  ChildProcess goal(goal_args(d, 1, 70, 52, -10, 120), temp_path("cancel_goal.log"));
  ASSERT_TRUE(sent(goal)) << goal.output();
  std::optional<ChildProcess> usv;
  usv.emplace(usv_args(config, d, state_file), temp_path("cancel_usv_1.log"));
  ASSERT_TRUE(wait_for_output(*usv, R"((plan [0-9]+ \(new goal\)))", 30s)) << usv->output();
  std::vector<std::string> cancel_args = goal_args(d, 1, 70, 52, 0, 1, true);
  cancel_args.insert(cancel_args.end(), {"--readers", "2"});  // the simulator's and usv_node's
  ChildProcess cancel(cancel_args, temp_path("cancel_cancel.log"));
  ASSERT_TRUE(wait_for_output(*usv, R"((goal 1: \(70.0, 52.0\) m cancelled))", 20s)) << usv->output();
  EXPECT_EQ(cancel.wait(20s), std::optional<int>(0));
  EXPECT_EQ(usv->stop(10s), std::optional<int>(0));

  usv.emplace(usv_args(config, d, state_file), temp_path("cancel_usv_2.log"));
  const auto next_id = wait_for_output(*usv, R"(next plan id ([0-9]+), goal 1 from probe \(cancelled\))", 20s);
  ASSERT_TRUE(next_id) << usv->output();
  EXPECT_GE(std::stoi(*next_id), 2);
  ASSERT_TRUE(wait_for_output(*usv, R"((refused goal: not_newer))", 20s)) << usv->output();
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(usv->stop(10s), std::optional<int>(0));
  const std::string log = usv->output();
  EXPECT_EQ(log.find("plan 1 ("), std::string::npos) << log;
  EXPECT_EQ(log.find("(new goal)"), std::string::npos) << "planned for the goal it had cancelled\n" << log;
  std::filesystem::remove(state_file);
}

// The scenario's goal is one writer's among others: once an operator's newer
// goal is out the simulator withdraws its own, and a usv_node starting after
// the operator's tool has gone finds no goal to sail to.
TEST(GoalContract, TheScenarioGoalIsWithdrawnOnceANewerGoalIsOut) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  configure(config, true);
  ChildProcess sim(sim_args(config, d), temp_path("withdraw_sim.log"));
  ASSERT_TRUE(wait_for_output(sim, "(scenario ')", 20s)) << sim.output();
  ChildProcess goal(goal_args(d, 100, 70, 52, 0, 1), temp_path("withdraw_goal.log"));
  ASSERT_TRUE(wait_for_output(sim, "(supersedes the scenario's)", 20s)) << sim.output();
  EXPECT_EQ(goal.wait(20s), std::optional<int>(0));
  ChildProcess usv(usv_args(config, d), temp_path("withdraw_usv.log"));
  ASSERT_TRUE(wait_for_output(usv, "(state: )", 20s)) << usv.output();
  std::this_thread::sleep_for(5s);  // beyond the 3 s it gathers goals
  EXPECT_EQ(usv.stop(10s), std::optional<int>(0));
  EXPECT_EQ(usv.output().find("goal 1: "), std::string::npos) << usv.output();
}

}  // namespace
}  // namespace tandem::testing
