// Tandem's three nodes (Fast DDS) and a client on another vendor's DDS
// (Cyclone DDS, tests/interop/cyclone_client.cpp) on one domain: the client
// reads the USV's state, its plans and every node's status, sends usv_node a
// goal that usv_node plans for, and is seen by usv_node as a peer.
//
// Cyclone DDS 0.10 binds its sockets to every address whatever its
// configuration says, so this test runs only inside a network namespace with
// nothing but loopback (ctest starts it under unshare -n; it refuses to run
// anywhere else).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "shared/core/network_namespace.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

const std::array<std::string, 3> kNodes{"sim_node", "uav_node", "usv_node"};
constexpr const char* kGoalId = "4242";

std::string node_path(const std::string& node) {
  const std::string dir = node == "sim_node" ? "sim" : node;
  return built_executable(dir + "/" + node);
}
std::string config_path(const std::string& node) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/" + node + ".yaml";
}

TEST(Interop, CycloneClientExchangesDataWithTandemNodes) {
  ASSERT_TRUE(core::only_loopback_in_this_network_namespace())
      << "run inside a network namespace with nothing but loopback: "
         "unshare -n sh -c 'ip link set lo up && exec interop_test'";
  DomainLease domain;
  const std::string d = std::to_string(domain.id());
  std::vector<std::unique_ptr<ChildProcess>> nodes;
  for (const auto& node : kNodes) {
    // --run-for: each node ends on its own even if this test is killed.
    nodes.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{node_path(node), "--config", config_path(node), "--domain", d, "--run-for", "150"},
        temp_path(node + "_interop.log")));
  }
  ChildProcess& usv = *nodes[2];
  ChildProcess client(
      {built_executable("tests/interop/cyclone_client"), "--domain", d, "--timeout-s", "90", "--goal-id", kGoalId,
       "--goal-x", "68", "--goal-y", "52", "--peers", "sim_node,uav_node,usv_node"},
      temp_path("cyclone_client.log"),
      {"CYCLONEDDS_URI=file://" + std::string(TANDEM_SOURCE_DIR) + "/tests/interop/cyclone_loopback.xml"});
  const auto rc = client.wait(120s);
  EXPECT_EQ(rc, std::optional<int>(0)) << client.output() << "\n--- usv_node:\n" << usv.output();
  const std::string client_out = client.output();
  std::cout << client_out;
  EXPECT_NE(client_out.find("cyclone_client: PASS"), std::string::npos);
  EXPECT_NE(client_out.find("writer tandem/usv/goal writes XCDR1"), std::string::npos) << client_out;

  // usv_node saw the client come up (its PeerMonitor) and took its goal.
  EXPECT_TRUE(wait_for_output(usv, "(peer cyclone_client up)", 5s).has_value()) << usv.output();
  EXPECT_TRUE(wait_for_output(usv, std::string("(goal ") + kGoalId + ": )", 1s).has_value()) << usv.output();

  for (std::size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(nodes[i]->stop(10s), std::optional<int>(0)) << kNodes[i] << "\n" << nodes[i]->output();
  }
  EXPECT_TRUE(shm_port_files(domain.id()).empty());
}

}  // namespace
}  // namespace tandem::testing
