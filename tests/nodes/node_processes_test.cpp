// The three executables as a user runs them: --help, bad configuration,
// discovery over the default loopback profile, the sockets they open, and a
// clean stop on SIGTERM.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;
const std::array<std::string, 3> kNodes{"sim_node", "uav_node", "usv_node"};

std::string node_path(const std::string& node) {
  const std::string dir = node == "sim_node" ? "sim" : node;
  return built_executable(dir + "/" + node);
}
std::string config_path(const std::string& node) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/" + node + ".yaml";
}
std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
TEST(NodeProcesses, HelpExitsZeroAndListsTheOptions) {
  for (const auto& node : kNodes) {
    ChildProcess p({node_path(node), "--help"}, temp_path(node + "_help.log"));
    EXPECT_EQ(p.wait(10s), std::optional<int>(0)) << node;
    EXPECT_NE(p.output().find("--config"), std::string::npos) << p.output();
    EXPECT_NE(p.output().find("--domain"), std::string::npos) << p.output();
  }
}

TEST(NodeProcesses, UnknownKeyIsAClearErrorNamingFileAndKey) {
  TempConfigDir config;
  for (const auto& node : kNodes) {
    config.append(node + ".yaml", "\nheartbeat_perod_s: 0.5\n");
    const std::string path = config.path(node + ".yaml");
    ChildProcess p({node_path(node), "--config", path}, temp_path(node + "_typo.log"));
    EXPECT_EQ(p.wait(10s), std::optional<int>(2)) << p.output();
    EXPECT_NE(p.output().find(path), std::string::npos) << p.output();
    EXPECT_NE(p.output().find("unknown key 'heartbeat_perod_s'"), std::string::npos) << p.output();
  }
}

TEST(NodeProcesses, BadValueIsAClearErrorNamingKeyAndExpectation) {
  TempConfigDir config;
  config.edit("usv_node.yaml", "period_s: 0.1", "period_s: fast");
  ChildProcess p({node_path("usv_node"), "--config", config.path("usv_node.yaml")}, temp_path("usv_bad_value.log"));
  EXPECT_EQ(p.wait(10s), std::optional<int>(2)) << p.output();
  EXPECT_NE(p.output().find("key 'control.period_s': expected a number"), std::string::npos) << p.output();

  // A broken scenario stops sim_node the same way, naming the scenario's key.
  config.edit("scenarios/paper.yaml", "height_m: 3.0", "height_m: -3.0");
  ChildProcess sim({node_path("sim_node"), "--config", config.path("sim_node.yaml")},
                   temp_path("sim_bad_scenario.log"));
  EXPECT_EQ(sim.wait(10s), std::optional<int>(2)) << sim.output();
  EXPECT_NE(sim.output().find("key 'obstacles[0].height_m'"), std::string::npos) << sim.output();

  ChildProcess missing({node_path("sim_node"), "--config", "/nonexistent/sim.yaml"}, temp_path("sim_missing.log"));
  EXPECT_EQ(missing.wait(10s), std::optional<int>(2));
  EXPECT_NE(missing.output().find("/nonexistent/sim.yaml: cannot open"), std::string::npos);
}

// Socket inodes of `pid` (from /proc/<pid>/fd).
std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      char target[256];
      const ssize_t n = ::readlink((dir + "/" + e->d_name).c_str(), target, sizeof(target) - 1);
      if (n <= 0) continue;
      target[n] = '\0';
      const std::string t = target;
      if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
    }
    ::closedir(d);
  }
  return inodes;
}

struct SocketRow {
  std::string table;  // "udp", "tcp", ...
  std::string local;  // hex address:port as the kernel prints it
};

// Every socket of `inodes` found in the kernel's tables for IP sockets.
std::vector<SocketRow> ip_sockets(pid_t pid, const std::set<std::string>& inodes) {
  std::vector<SocketRow> rows;
  for (const std::string table : {"udp", "udp6", "tcp", "tcp6", "raw", "raw6"}) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/net/" + table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string sl, local, remote, state, queues, timer, retr, uid, timeout, inode;
      fields >> sl >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
      if (inodes.count(inode)) rows.push_back({table, local});
    }
  }
  return rows;
}

// The three nodes find each other over the default profile; every IP socket
// they open is UDP bound to 127.0.0.1, no multicast group is joined, and
// SIGTERM stops each cleanly, leaving nothing in /dev/shm.
TEST(NodeProcesses, ThreeNodesDiscoverEachOtherOnLoopbackOnlyAndStopCleanly) {
  DomainLease domain;
  std::vector<std::unique_ptr<ChildProcess>> nodes;
  for (const auto& node : kNodes) {
    nodes.push_back(
        std::make_unique<ChildProcess>(std::vector<std::string>{node_path(node), "--config", config_path(node),
                                                                "--domain", std::to_string(domain.id())},
                                       temp_path(node + ".log")));
  }
  // Each node reports both others up.
  const auto until = std::chrono::steady_clock::now() + 20s;
  auto all_up = [&] {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      for (std::size_t j = 0; j < kNodes.size(); ++j) {
        if (i != j && nodes[i]->output().find("peer " + kNodes[j] + " up") == std::string::npos) {
          return false;
        }
      }
    }
    return true;
  };
  while (!all_up() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(all_up()) << nodes[0]->output() << nodes[1]->output() << nodes[2]->output();
  std::this_thread::sleep_for(1s);  // let user traffic flow too

  const std::string loopback = "0100007F";  // 127.0.0.1 as /proc/net prints it
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto inodes = socket_inodes(nodes[i]->pid());
    const auto rows = ip_sockets(nodes[i]->pid(), inodes);
    EXPECT_FALSE(rows.empty()) << kNodes[i];
    for (const auto& row : rows) {
      EXPECT_EQ(row.table, "udp") << kNodes[i] << " has a " << row.table << " socket";
      EXPECT_EQ(row.local.substr(0, 8), loopback) << kNodes[i] << " bound " << row.local;
    }
  }
  // Fast DDS's discovery group 239.255.0.1, as /proc/net/igmp prints it.
  const std::string igmp = read_file("/proc/" + std::to_string(nodes[0]->pid()) + "/net/igmp");
  EXPECT_EQ(igmp.find("0100FFEF"), std::string::npos) << igmp;

  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(nodes[i]->stop(5s), std::optional<int>(0)) << nodes[i]->output();
    EXPECT_NE(nodes[i]->output().find("summary:"), std::string::npos) << nodes[i]->output();
  }
  // The USV commanded thrust from the simulated state, and the simulator got it.
  EXPECT_EQ(nodes[2]->output().find("received 0 VesselState"), std::string::npos);
  EXPECT_EQ(nodes[0]->output().find("received 0 ThrusterCommand"), std::string::npos);
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

}  // namespace
}  // namespace tandem::testing

namespace tandem::testing {
namespace {

// uav_node fed by sim_node over DDS: its ObstacleClouds (the trained
// network's segmentation, projected with the frame's depth) line up with the
// scenario's true obstacles.
TEST(NodeProcesses, UavNodeCloudsFromTheSimulatorsCameraLineUpWithTheObstacles) {
  DomainLease domain;
  TempConfigDir config;
  const std::string d = std::to_string(domain.id());
  ChildProcess checker(
      {built_executable("tests/dds_probe"), "check-camera-clouds", "--domain", d, "--scenario",
       config.path("scenarios/paper.yaml"), "--clouds", "15", "--within-m", "0.6", "--timeout-s", "40"},
      temp_path("cloud_checker.log"));
  ChildProcess uav({node_path("uav_node"), "--config", config.path("uav_node.yaml"), "--domain", d},
                   temp_path("uav_clouds.log"));
  ChildProcess sim({node_path("sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d},
                   temp_path("sim_clouds.log"));
  const auto rc = checker.wait(60s);
  EXPECT_EQ(rc, std::optional<int>(0)) << checker.output() << uav.output();
  EXPECT_EQ(sim.stop(10s), std::optional<int>(0)) << sim.output();
  EXPECT_EQ(uav.stop(10s), std::optional<int>(0)) << uav.output();
  EXPECT_NE(uav.output().find("perception (network)"), std::string::npos) << uav.output();
}

// uav_node's perception refuses malformed CameraFrames with a counted reason
// and goes on: good frames after them are segmented and become clouds.
TEST(NodeProcesses, UavNodeRefusesMalformedCameraFramesAndGoesOn) {
  DomainLease domain;
  TempConfigDir config;
  const std::string d = std::to_string(domain.id());
  ChildProcess uav({node_path("uav_node"), "--config", config.path("uav_node.yaml"), "--domain", d},
                   temp_path("uav_camera.log"));
  ChildProcess camera({built_executable("tests/dds_probe"), "publish-camera", "--domain", d, "--bad", "6", "--for-s",
                       "2", "--period-s", "0.1"},
                      temp_path("camera_probe.log"));
  EXPECT_EQ(camera.wait(30s), std::optional<int>(0)) << camera.output();
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(uav.stop(10s), std::optional<int>(0)) << uav.output();
  const std::string out = uav.output();
  EXPECT_NE(out.find("perception (network)"), std::string::npos) << out;
  // Each malformed kind counted under its reason (the source keeps the
  // newest frame, so one of a pair may be overtaken before it is read).
  for (const char* reason : {"x image of 100 bytes", "x unknown encoding 'yuv422'", "x non-finite camera pose"}) {
    EXPECT_TRUE(std::regex_search(out, std::regex(std::string("[12] ") + reason))) << reason << "\n" << out;
  }
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(out, m, std::regex(R"(perception \(network\): ([0-9]+) frames, ([0-9]+) ObstacleCloud)")))
      << out;
  EXPECT_GE(std::stoi(m[1]), 5) << "good frames after the bad ones are processed";
  EXPECT_EQ(m[1], m[2]);
}

}  // namespace
}  // namespace tandem::testing

namespace tandem::testing {
namespace {

// --run-for ends each node on its own (its threads included) with exit code 0.
TEST(NodeProcesses, RunForStopsEachNodeCleanly) {
  DomainLease domain;
  for (const auto& node : kNodes) {
    ChildProcess p(
        {node_path(node), "--config", config_path(node), "--domain", std::to_string(domain.id()), "--run-for", "1.5"},
        temp_path(node + "_run_for.log"));
    EXPECT_EQ(p.wait(20s), std::optional<int>(0)) << node << "\n" << p.output();
  }
}

}  // namespace
}  // namespace tandem::testing
