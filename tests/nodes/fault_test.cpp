// Faults during whole missions: a node killed as a crash would (SIGKILL)
// and started again, and the simulator restarted. The survivors notice in
// time, act safely, and the mission still ends at the goal without
// collision.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <regex>
#include <thread>

#include "tests/support/mission_harness.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kHullHalfWidth_m = 0.54;

void expect_safe_arrival(const MissionHarness::Result& r) {
  EXPECT_TRUE(r.arrived) << r.outputs.at("usv_node");
  EXPECT_TRUE(r.figures.arrived);
  EXPECT_GT(r.figures.min_clearance_m, kHullHalfWidth_m) << "the hull touched an obstacle";
  for (const auto& [name, code] : r.exit_codes) EXPECT_EQ(code, 0) << name << ":\n" << r.outputs.at(name);
}

// The number in "(N ObstacleCloud accepted so far)" after `from`.
long accepted_so_far(const std::string& log, std::size_t from) {
  static const std::regex re(R"(\(([0-9]+) ObstacleCloud accepted so far\))");
  std::smatch m;
  const std::string rest = log.substr(from);
  return std::regex_search(rest, m, re) ? std::stol(m[1]) : -1;
}

// The UAV's process dies mid-mission: usv_node reports it within its
// liveliness lease, slows down and sails on its last map and its own range
// scans; uav_node started again is found again and its clouds are fused.
// The long crossing leaves the restarted node (seconds to start on a busy
// machine, while the lockstep simulation runs on) time to send its clouds.
TEST(Faults, TheUavKilledMidMissionIsReportedAndTheUsvSailsOnThenUsesItsCloudsAgain) {
  MissionHarness mission("paper_long", /*lockstep=*/true);
  mission.start();
  ASSERT_NE(mission.wait_for("usv_node", "state: tracking", 90s), std::string::npos) << mission.output("usv_node");
  std::this_thread::sleep_for(2s);
  const double killed_at = time_of_day_now_s();
  mission.kill("uav_node", SIGKILL);
  const auto lost = mission.wait_for("usv_node", "peer uav_node lost", 5s);
  ASSERT_NE(lost, std::string::npos) << mission.output("usv_node");
  const std::string usv_log = mission.node("usv_node").output();
  const double detection_s = log_time_of_day_s(usv_log, lost) - killed_at;
  std::printf("UAV loss reported %.3f s after the kill\n", detection_s);
  EXPECT_LT(detection_s, 1.1) << "liveliness lease 1 s";
  const auto slowed = mission.wait_for("usv_node", "UAV lost: sailing on the last map", 2s, lost);
  ASSERT_NE(slowed, std::string::npos);
  EXPECT_NE(mission.wait_for("usv_node", "(UAV lost)", 5s, slowed), std::string::npos)
      << "a plan at the slower speed" << mission.output("usv_node");
  const long accepted_when_lost = accepted_so_far(mission.node("usv_node").output(), slowed);
  ASSERT_GT(accepted_when_lost, 0);

  std::this_thread::sleep_for(3s);
  const double restarted_at = time_of_day_now_s();
  mission.restart("uav_node");
  const auto back = mission.wait_for("usv_node", "UAV back", 15s, slowed);
  ASSERT_NE(back, std::string::npos) << mission.output("usv_node");
  EXPECT_TRUE(mission.wait_for_arrival(150s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  expect_safe_arrival(r);
  const std::string& final_log = r.outputs.at("usv_node");
  // No cloud between the loss and the restart. The restarted node's first
  // cloud may come before its status does: then it is the next one after
  // the loss, and it arrived after the restart.
  const auto early = final_log.find("an ObstacleCloud arrived while the UAV is marked lost", slowed);
  std::printf("the restarted UAV's first cloud came %s its status\n", early != std::string::npos ? "before" : "after");
  if (early != std::string::npos) {
    EXPECT_GE(log_time_of_day_s(final_log, early), restarted_at) << final_log.substr(slowed);
    EXPECT_EQ(accepted_so_far(final_log, early), accepted_when_lost + 1) << final_log.substr(slowed);
  } else {
    EXPECT_EQ(accepted_so_far(final_log, back), accepted_when_lost) << final_log.substr(slowed);
  }
  static const std::regex fused(R"(fused ([0-9]+) ObstacleCloud and)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(final_log, m, fused)) << final_log;
  EXPECT_GT(std::stol(m[1]), accepted_when_lost + 10) << "the restarted UAV's clouds were fused";
}

// usv_node dies mid-mission in real time: sim_node's command watchdog zeroes
// the thrust within its time; usv_node started again takes the goal (latched)
// and the vessel's state as they are and finishes the mission.
TEST(Faults, TheUsvKilledMidMissionLeavesTheVesselWithoutThrustAndARestartedUsvFinishes) {
  MissionHarness mission("paper", /*lockstep=*/false);
  mission.start();
  ASSERT_NE(mission.wait_for("usv_node", "state: tracking", 60s), std::string::npos) << mission.output("usv_node");
  std::this_thread::sleep_for(4s);
  const double killed_at = time_of_day_now_s();
  mission.kill("usv_node", SIGKILL);
  const auto tripped = mission.wait_for("sim_node", "watchdog: no fresh ThrusterCommand", 3s);
  ASSERT_NE(tripped, std::string::npos) << mission.output("sim_node");
  const double stop_s = log_time_of_day_s(mission.node("sim_node").output(), tripped) - killed_at;
  std::printf("thrust zeroed %.3f s after the USV's kill\n", stop_s);
  EXPECT_LT(stop_s, 0.5 + 0.2) << "command watchdog 0.5 s, plus a state period and scheduling";

  std::this_thread::sleep_for(2s);
  mission.restart("usv_node");
  EXPECT_TRUE(mission.wait_for_arrival(90s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  expect_safe_arrival(r);
  // The second usv_node took the goal (latched) and planned from where the
  // vessel lay. Its first plan may be replaced before the control loop takes
  // it (a cloud changed the map meanwhile) and is then not logged, so the
  // first plan logged is the one checked, whatever its number.
  const std::string second = mission.node("usv_node").output();
  const auto goal_at = second.find("goal 1:");
  ASSERT_NE(goal_at, std::string::npos) << second;
  static const std::regex plan_line(R"(plan [0-9]+ \([^)]+\): (\w+))");
  std::smatch m;
  const std::string after_goal = second.substr(goal_at);
  ASSERT_TRUE(std::regex_search(after_goal, m, plan_line)) << second;
  EXPECT_EQ(m[1], "success") << second;
}

// sim_node is restarted mid-mission (real time): the world starts again at
// the scenario's start. The nodes find the new simulator, and usv_node,
// far off its reference, plans again from where the vessel now is and
// reaches the goal.
TEST(Faults, ARestartedSimulatorIsFoundAgainAndTheMissionGoesOn) {
  MissionHarness mission("paper", /*lockstep=*/false);
  mission.start();
  ASSERT_NE(mission.wait_for("usv_node", "state: tracking", 60s), std::string::npos) << mission.output("usv_node");
  std::this_thread::sleep_for(3s);
  mission.kill("sim_node", SIGTERM);
  const auto lost = mission.wait_for("usv_node", "peer sim_node lost", 5s);
  ASSERT_NE(lost, std::string::npos) << mission.output("usv_node");
  std::this_thread::sleep_for(1s);
  mission.restart("sim_node");
  EXPECT_NE(mission.wait_for("usv_node", "peer sim_node up", 10s, lost), std::string::npos)
      << mission.output("usv_node");
  EXPECT_NE(mission.wait_for("uav_node", "peer sim_node up", 10s, mission.node("uav_node").output().rfind("lost")),
            std::string::npos);
  EXPECT_TRUE(mission.wait_for_arrival(120s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  expect_safe_arrival(r);
}

}  // namespace
}  // namespace tandem::testing
