// px4_bridge between Tandem's UAV topics and PX4's own DDS topics, here
// sim_node's emulation of a PX4 drone: the UAV's state reaches Tandem only
// through the bridge (sim_node publishes none while it emulates PX4), and
// UavSetpoints fly the simulated drone once the bridge has it in offboard
// mode. When the setpoints stop, the bridge stops its offboard stream and
// PX4 fails safe to hold.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

TEST(Px4Bridge, FliesTheSimulatedDroneThroughPx4sTopicsAndLetsPx4HoldWhenSetpointsStop) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  // PX4's local origin away from the world's, on both sides: the bridge's
  // frame conversion is part of what arrives.
  config.enable_px4_emulator();
  config.edit("sim_node.yaml", "local_origin_in_world_m: [0.0, 0.0, 0.0]",
              "local_origin_in_world_m: [12.0, -7.0, 0.5]");
  config.edit("px4_bridge.yaml", "px4_origin_in_world_m: [0.0, 0.0, 0.0]", "px4_origin_in_world_m: [12.0, -7.0, 0.5]");
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("px4_sim.log"));
  ChildProcess bridge(
      {built_executable("bridges/px4/px4_bridge"), "--config", config.path("px4_bridge.yaml"), "--domain", d},
      temp_path("px4_bridge.log"));
  ChildProcess pilot({built_executable("tests/dds_probe"), "fly-uav", "--domain", d, "--for-s", "9", "--within-m",
                      "0.5", "--timeout-s", "15"},
                     temp_path("px4_pilot.log"));
  EXPECT_EQ(pilot.wait(40s), std::optional<int>(0)) << pilot.output() << bridge.output() << sim.output();
  // No more setpoints: the bridge stops streaming, PX4's offboard times out.
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(bridge.stop(5s), std::optional<int>(0)) << bridge.output();
  EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();

  const std::string bridge_log = bridge.output();
  const std::regex summary(
      R"(summary: received ([0-9]+) VehicleOdometry \(([0-9]+) rejected\), ([0-9]+) VehicleStatus, ([0-9]+) UavSetpoint; published ([0-9]+) UavState; sent ([0-9]+) TrajectorySetpoint, ([0-9]+) offboard mode and ([0-9]+) arm requests; entered offboard ([0-9]+) times)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(bridge_log, m, summary)) << bridge_log;
  EXPECT_GE(std::stoi(m[1]), 200);  // 20 Hz odometry over 10 s and more
  EXPECT_EQ(m[2], "0");             // none refused
  EXPECT_GE(std::stoi(m[3]), 20);   // PX4's status, 5 Hz
  EXPECT_GE(std::stoi(m[4]), 60);   // the pilot's setpoints
  EXPECT_EQ(m[5], m[1]);            // every odometry became a UavState
  EXPECT_GE(std::stoi(m[6]), 100);  // streamed at 20 Hz while the setpoints came
  EXPECT_EQ(m[7], "1");             // asked once for offboard, and got it
  EXPECT_EQ(m[8], "0");             // the emulated drone hovers armed: no arm request
  EXPECT_EQ(m[9], "1");
  // Its NodeStatus: waiting, streaming, offboard, then stale once the pilot stopped.
  const auto offboard_at = bridge_log.find("status: offboard");
  ASSERT_NE(offboard_at, std::string::npos) << bridge_log;
  EXPECT_LT(bridge_log.find("status: streaming"), offboard_at) << bridge_log;
  EXPECT_NE(bridge_log.find("status: setpoints_stale", offboard_at), std::string::npos) << bridge_log;
  // PX4's side: the heartbeat's loss put it in hold, and sim_node published
  // no UavState of its own.
  const std::string sim_log = sim.output();
  EXPECT_NE(sim_log.find("1 offboard losses; mode at the end 4 (hold)"), std::string::npos) << sim_log;
  EXPECT_NE(sim_log.find("(1 accepted)"), std::string::npos) << sim_log;
}

}  // namespace
}  // namespace tandem::testing
