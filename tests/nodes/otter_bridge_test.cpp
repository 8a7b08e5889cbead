// otter_bridge between DDS and the Otter's on-board system, here sim_node's
// emulation of it on 127.0.0.1: the vessel's state reaches DDS only through
// the bridge (sim_node publishes none while it emulates the OBS), and
// ThrusterCommands sent over DDS drive the simulated hull; when they stop,
// the bridge sends the OBS the abort (drift) command.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

TEST(OtterBridge, CarriesTheVesselsStateAndCommandsBetweenDdsAndTheObs) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  config.enable_otter_emulator();
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("bridge_sim.log"));
  const auto port = emulated_otter_port(sim, 15s);
  ASSERT_TRUE(port) << sim.output();

  ChildProcess bridge({built_executable("bridges/otter/otter_bridge"), "--config", config.path("otter_bridge.yaml"),
                       "--domain", d, "--port", *port},
                      temp_path("bridge_bridge.log"));
  ChildProcess driver({built_executable("tests/dds_probe"), "drive-vessel", "--domain", d, "--for-s", "6"},
                      temp_path("bridge_driver.log"));
  EXPECT_EQ(driver.wait(30s), std::optional<int>(0)) << driver.output() << bridge.output();
  // No more commands: after command_timeout_s the bridge sends aborts.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(bridge.stop(5s), std::optional<int>(0)) << bridge.output();
  EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();
  const std::regex summary(
      R"(summary: ([0-9]+) connects, ([0-9]+) drops, ([0-9]+) sentences accepted, ([0-9]+) rejected; received ([0-9]+) ThrusterCommand, sent ([0-9]+) manual and ([0-9]+) abort commands; published ([0-9]+) VesselState)");
  const std::string bridge_log = bridge.output();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(bridge_log, m, summary)) << bridge_log;
  EXPECT_EQ(m[1], "1");            // one connection
  EXPECT_EQ(m[2], "0");            // never dropped
  EXPECT_EQ(m[4], "0");            // nothing rejected
  EXPECT_GE(std::stoi(m[5]), 40);  // the driver's commands arrived
  EXPECT_GE(std::stoi(m[6]), 40);  // and went out as PMARMAN
  EXPECT_GE(std::stoi(m[7]), 5);   // aborts: before the first command and after the last
  EXPECT_GE(std::stoi(m[8]), 50);  // the OBS's telemetry as VesselState (10 Hz)
  // Its NodeStatus went from aborting (no command yet) to connected while
  // the driver commanded, and back to aborting after it stopped.
  const auto connected_at = bridge_log.find("status: connected");
  ASSERT_NE(connected_at, std::string::npos) << bridge_log;
  EXPECT_NE(bridge_log.find("status: aborting", connected_at), std::string::npos) << bridge_log;
  // sim_node published no VesselState of its own.
  EXPECT_NE(sim.output().find("published 0 VesselState"), std::string::npos) << sim.output();
}

// Commands stamped on a clock that is far off the bridge's (older than their
// own validity, or seconds ahead) are refused with their reason and never
// reach the OBS.
TEST(OtterBridge, RefusesCommandsStampedFarFromItsClock) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  config.enable_otter_emulator();
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("bridge_stamp_sim.log"));
  const auto port = emulated_otter_port(sim, 15s);
  ASSERT_TRUE(port) << sim.output();
  ChildProcess bridge({built_executable("bridges/otter/otter_bridge"), "--config", config.path("otter_bridge.yaml"),
                       "--domain", d, "--port", *port},
                      temp_path("bridge_stamp_bridge.log"));
  for (const char* offset : {"-5", "5"}) {
    ChildProcess driver({built_executable("tests/dds_probe"), "drive-vessel", "--domain", d, "--for-s", "2",
                         "--stamp-offset-s", offset},
                        temp_path("bridge_stamp_driver.log"));
    EXPECT_TRUE(driver.wait(30s).has_value()) << driver.output();
  }
  EXPECT_EQ(bridge.stop(5s), std::optional<int>(0)) << bridge.output();
  const std::string log = bridge.output();
  EXPECT_NE(log.find("refused ThrusterCommand: stale"), std::string::npos) << log;
  EXPECT_NE(log.find("refused ThrusterCommand: future"), std::string::npos) << log;
  EXPECT_NE(log.find("received 0 ThrusterCommand, sent 0 manual"), std::string::npos) << log;
}

// Waits until `text` appears in the child's output after position `from`;
// returns where, or npos on timeout.
std::size_t wait_for_text(const ChildProcess& child, const std::string& text, std::size_t from,
                          std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto at = child.output().find(text, from);
    if (at != std::string::npos || std::chrono::steady_clock::now() >= until) return at;
    std::this_thread::sleep_for(20ms);
  }
}

// The OBS goes away (sim_node stops) and comes back on the same port: the
// bridge reports "disconnected", reconnects by itself with back-off, and
// the vessel is commanded through it again.
TEST(OtterBridge, ReportsTheLostObsAndReconnectsWhenItIsBack) {
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  TempConfigDir config;
  config.enable_otter_emulator();
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  const std::vector<std::string> sim_command{built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"),
                                             "--domain", d};
  auto sim = std::make_unique<ChildProcess>(sim_command, temp_path("reconnect_sim1.log"));
  const auto port = emulated_otter_port(*sim, 15s);
  ASSERT_TRUE(port) << sim->output();
  ChildProcess bridge({built_executable("bridges/otter/otter_bridge"), "--config", config.path("otter_bridge.yaml"),
                       "--domain", d, "--port", *port},
                      temp_path("reconnect_bridge.log"));
  // Connected (and aborting: no commands yet).
  const auto first = wait_for_text(bridge, "status: aborting", 0, 15s);
  ASSERT_NE(first, std::string::npos) << bridge.output();
  // The OBS goes away.
  EXPECT_EQ(sim->stop(5s), std::optional<int>(0)) << sim->output();
  const auto lost = wait_for_text(bridge, "status: disconnected", first, 10s);
  ASSERT_NE(lost, std::string::npos) << bridge.output();
  // It comes back on the same port; a driver commands the vessel through it.
  config.edit("sim_node.yaml", "port: 0", "port: " + *port);
  sim = std::make_unique<ChildProcess>(sim_command, temp_path("reconnect_sim2.log"));
  EXPECT_NE(wait_for_text(bridge, "status: aborting", lost, 20s), std::string::npos) << bridge.output();
  ChildProcess driver({built_executable("tests/dds_probe"), "drive-vessel", "--domain", d, "--for-s", "5"},
                      temp_path("reconnect_driver.log"));
  EXPECT_EQ(driver.wait(30s), std::optional<int>(0)) << driver.output() << bridge.output();
  EXPECT_EQ(bridge.stop(5s), std::optional<int>(0)) << bridge.output();
  EXPECT_EQ(sim->stop(5s), std::optional<int>(0)) << sim->output();
  const std::string bridge_log = bridge.output();
  EXPECT_NE(bridge_log.find("status: connected", lost), std::string::npos) << bridge_log;
  EXPECT_NE(bridge_log.find("summary: 2 connects, 1 drops"), std::string::npos) << bridge_log;
}

}  // namespace
}  // namespace tandem::testing
