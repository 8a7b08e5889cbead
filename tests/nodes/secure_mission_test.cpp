// The mission with DDS Security on every node (the test PKI): authenticated,
// access-controlled by role, encrypted; it still reaches the goal.
#include <gtest/gtest.h>

#include <chrono>

#include "tests/support/mission_harness.hpp"
#include "tests/support/test_pki.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

TEST(Security, SecuredNodesCompleteTheMission) {
  const TestPki pki;
  // No recorder: it holds no identity, and an outsider sees nothing.
  MissionHarness mission("paper", /*lockstep=*/true, /*record=*/false);
  for (const char* node : {"sim_node.yaml", "usv_node.yaml", "uav_node.yaml"}) {
    mission.config().edit(node, "  profile: loopback", pki.yaml());
  }
  mission.start();
  EXPECT_TRUE(mission.wait_for_arrival(180s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  EXPECT_TRUE(r.arrived) << r.outputs.at("usv_node");
  for (const auto& [name, code] : r.exit_codes) EXPECT_EQ(code, 0) << name << ":\n" << r.outputs.at(name);
  // The nodes found each other through the secured discovery.
  EXPECT_NE(r.outputs.at("usv_node").find("peer uav_node up"), std::string::npos);
  EXPECT_NE(r.outputs.at("usv_node").find("peer sim_node up"), std::string::npos);
}

}  // namespace
}  // namespace tandem::testing
