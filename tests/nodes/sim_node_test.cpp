// sim_node as another process sees it: every scenario served over DDS, and
// lockstep with usv_node on simulated time, faster than real time.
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

const char* kScenarios[] = {"paper", "paper_long", "sparse_blocks", "dense_blocks",
                            "narrow_channel", "harbour", "crossing_vessels", "random"};

std::string sim_node() { return built_executable("sim/sim_node"); }

// Each scenario: another process receives every topic sim_node publishes
// (estimated and true vessel state, UAV state, camera frames with depth,
// range scans, the clock and the scenario's goal).
TEST(SimNode, ServesEveryScenarioOverDds) {
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    DomainLease domain;
    const std::string scenario = std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
    ChildProcess listener({built_executable("tests/dds_probe"), "sim-topics", "--domain",
                           std::to_string(domain.id()), "--timeout-s", "20"},
                          temp_path(std::string("sim_listener_") + name + ".log"));
    ChildProcess sim({sim_node(), "--config", std::string(TANDEM_SOURCE_DIR) + "/config/sim_node.yaml",
                      "--scenario", scenario, "--domain", std::to_string(domain.id())},
                     temp_path(std::string("sim_") + name + ".log"));
    const auto rc = listener.wait(30s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 0) << listener.output() << sim.output();
    EXPECT_EQ(sim.stop(5s), std::optional<int>(0)) << sim.output();
    EXPECT_NE(sim.output().find(std::string("scenario '") + name + "'"), std::string::npos);
  }
}

double speedup_of(const std::string& summary) {
  std::smatch m;
  if (std::regex_search(summary, m, std::regex(R"(s wall \(([0-9.]+)x\))"))) return std::stod(m[1]);
  return 0.0;
}

// Lockstep: sim_node waits for usv_node's answer to every state, and the
// pair runs on simulated time faster than the wall clock. The camera is off
// here: this measures the control loop (with the camera at 10 Hz rendering
// bounds the pace, see the README).
TEST(SimNode, LockstepWithTheUsvRunsFasterThanRealTime) {
  DomainLease domain;
  TempConfigDir config;
  config.edit("sim_node.yaml", "mode: realtime", "mode: lockstep");
  config.edit("sim_node.yaml", "duration_s: 0 ", "duration_s: 20 ");
  config.edit("sim_node.yaml", "camera_period_s: 0.1", "camera_period_s: 0");
  config.edit("usv_node.yaml", "time_source: wall", "time_source: sim");
  const std::string d = std::to_string(domain.id());
  ChildProcess usv({built_executable("usv_node/usv_node"), "--config", config.path("usv_node.yaml"),
                    "--domain", d},
                   temp_path("lockstep_usv.log"));
  // Let the USV's reader exist first, so the simulator waits for it from the start.
  std::this_thread::sleep_for(1s);
  ChildProcess sim({sim_node(), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("lockstep_sim.log"));
  const auto rc = sim.wait(60s);
  ASSERT_TRUE(rc.has_value()) << sim.output();
  EXPECT_EQ(*rc, 0) << sim.output();
  EXPECT_EQ(usv.stop(5s), std::optional<int>(0)) << usv.output();
  const std::string out = sim.output();
  EXPECT_NE(out.find("simulated 20.0 s"), std::string::npos) << out;
  EXPECT_GT(speedup_of(out), 3.0) << out;
  // The USV answered (nearly) every one of the 200 states.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(received ([0-9]+) ThrusterCommand)"))) << out;
  EXPECT_GE(std::stoi(m[1]), 190) << out;
  EXPECT_NE(usv.output().find("state: seeking_goal"), std::string::npos) << usv.output();
}

}  // namespace
}  // namespace tandem::testing
