// Soak: the mission in lockstep, faster than real time, for a long stretch
// of simulated time, the goal moving back and forth between the paper
// crossing's ends every 45 s. Sampled every few seconds: each node's
// resident memory, and usv_node's CPU time per control cycle. At the end:
// memory grew by no more than a stated bound after the warm-up, the CPU per
// cycle stayed within a factor of its first value, and every sample on the
// reliable topics arrived (ThrusterCommands, ObstacleClouds).
//
// The suite runs 2 simulated minutes; the long run:
//   TANDEM_SOAK_SIM_MIN=30 build/tests/soak_test
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "shared/dds/node_status.hpp"
#include "tests/support/mission_harness.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

double resident_mib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double value_of(const msg::NodeStatus& s, const std::string& key) {
  for (const auto& v : s.values()) {
    if (v.key() == key) return v.value();
  }
  return -1.0;
}

TEST(Soak, AMissionLoopHoldsItsMemoryCpuAndReliableSamples) {
  const char* env = std::getenv("TANDEM_SOAK_SIM_MIN");
  const double sim_minutes = env ? std::atof(env) : 2.0;
  const double sim_s = 60.0 * sim_minutes;
  MissionHarness mission("paper", /*lockstep=*/true);
  // The goal back and forth between the crossing's ends, every 45 s.
  std::string changes = "goal_changes:\n";
  for (int i = 1; 45.0 * i < sim_s; ++i) {
    changes += "  - {at_s: " + std::to_string(45 * i) + (i % 2 ? ", x_m: 20, y_m: 50}\n" : ", x_m: 70, y_m: 52}\n");
  }
  mission.config().append("scenarios/paper.yaml", changes);
  mission.config().edit("sim_node.yaml", "  duration_s: 0 ", "  duration_s: " + std::to_string(sim_s) + " ");

  // A participant of the test's own, to read the nodes' NodeStatus.
  auto participant = std::make_unique<dds::Participant>("soak_monitor", test_dds_config(mission.domain()));
  auto peers = std::make_unique<dds::PeerMonitor>(*participant, "soak_monitor");
  mission.start();

  struct Sample {
    double sim_s, usv_cpu_s, cycles;
    double rss_mib[3];
  };
  std::vector<Sample> samples;
  const char* nodes[] = {"usv_node", "uav_node", "sim_node"};
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(sim_s * 1.5 + 120.0);
  while (mission.node("sim_node").running() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(5s);
    const auto sim = peers->last_status("sim_node");
    const auto usv = peers->last_status("usv_node");
    if (!sim || !usv) continue;
    Sample s{value_of(*sim, "sim_time_s"),
             cpu_seconds(mission.node("usv_node").pid()),
             value_of(*usv, "thrust_commands_tx"),
             {}};
    for (int i = 0; i < 3; ++i) s.rss_mib[i] = resident_mib(mission.node(nodes[i]).pid());
    if (s.rss_mib[2] > 0.0) samples.push_back(s);
  }
  // Let what is in flight arrive before the nodes stop; the monitor goes first.
  std::this_thread::sleep_for(2s);
  peers.reset();
  participant.reset();
  const MissionHarness::Result r = mission.finish();
  ASSERT_GE(samples.size(), 4u);

  // Memory: from the first sample after a fifth of the run to the last.
  const auto warm =
      std::find_if(samples.begin(), samples.end(), [&](const Sample& s) { return s.sim_s >= 0.2 * sim_s; });
  ASSERT_NE(warm, samples.end());
  std::printf("soak: %.0f simulated s, %zu samples\n", samples.back().sim_s, samples.size());
  for (int i = 0; i < 3; ++i) {
    const double growth = samples.back().rss_mib[i] - warm->rss_mib[i];
    std::printf("  %s: resident %.1f MiB after the warm-up, %.1f MiB at the end (%+.1f MiB)\n", nodes[i],
                warm->rss_mib[i], samples.back().rss_mib[i], growth);
    EXPECT_LE(growth, std::max(16.0, 0.1 * warm->rss_mib[i])) << nodes[i] << " grows";
  }
  // CPU per control cycle, window by window.
  std::vector<double> per_cycle_ms;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double cycles = samples[i].cycles - samples[i - 1].cycles;
    if (cycles >= 20) per_cycle_ms.push_back(1e3 * (samples[i].usv_cpu_s - samples[i - 1].usv_cpu_s) / cycles);
  }
  ASSERT_GE(per_cycle_ms.size(), 3u);
  const auto [lo, hi] = std::minmax_element(per_cycle_ms.begin() + 1, per_cycle_ms.end());
  std::printf("  usv_node CPU per control cycle: first %.2f ms, then %.2f .. %.2f ms\n", per_cycle_ms.front(), *lo,
              *hi);
  EXPECT_LE(*hi, 3.0 * std::max(*lo, 0.5)) << "CPU per cycle is not stable";

  // Reliable topics: what was sent arrived.
  const std::string& usv = r.outputs.at("usv_node");
  const std::string& sim = r.outputs.at("sim_node");
  const std::string& uav = r.outputs.at("uav_node");
  const std::regex thrust_sent_re(R"(sent ([0-9]+) ThrusterCommand)");
  const std::regex thrust_received_re(R"(received ([0-9]+) ThrusterCommand)");
  std::smatch sent, received;
  ASSERT_TRUE(std::regex_search(usv, sent, thrust_sent_re)) << usv;
  ASSERT_TRUE(std::regex_search(sim, received, thrust_received_re)) << sim;
  std::printf("  ThrusterCommand: %s sent, %s received\n", sent[1].str().c_str(), received[1].str().c_str());
  EXPECT_EQ(sent[1].str(), received[1].str());
  const std::regex clouds_sent_re(R"(([0-9]+) frames, ([0-9]+) ObstacleCloud)");
  const std::regex clouds_fused_re(R"(fused ([0-9]+) ObstacleCloud)");
  std::smatch a, b;
  ASSERT_TRUE(std::regex_search(uav, a, clouds_sent_re)) << uav;
  ASSERT_TRUE(std::regex_search(usv, b, clouds_fused_re)) << usv;
  std::printf("  ObstacleCloud: %s sent, %s fused\n", a[2].str().c_str(), b[1].str().c_str());
  EXPECT_EQ(a[2].str(), b[1].str());
  EXPECT_NE(usv.find("refused ObstacleCloud: none"), std::string::npos);
  EXPECT_GT(r.figures.min_clearance_m, 0.54) << "the hull touched an obstacle";
}

}  // namespace
}  // namespace tandem::testing
