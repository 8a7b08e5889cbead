// Whole missions over a lossy network: the vehicles' DDS traffic (what
// usv_node and uav_node send) goes through Fast DDS's test transport, which
// drops datagrams at random, or all of them for a while (a partition). The
// simulator's own traffic (the world's sensors, the vessel's own state) is
// not dropped: on the real vehicles it does not cross the radio link.
//
// The lossy transport cannot be bound to 127.0.0.1, so these tests run only
// inside a network namespace with nothing but loopback: ctest starts them
// through `unshare -n` (tests/CMakeLists.txt), and the participants refuse
// the profile anywhere else.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/support/mission_harness.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kHullHalfWidth_m = 0.54;

// usv_node's and uav_node's traffic UDP only and lossy: between the two
// vehicles, from usv_node to the vessel and from uav_node to the simulator,
// every datagram may be lost. (The camera's frames come to uav_node over
// UDP too, from the simulator, whose sends are not dropped.)
void make_vehicles_lossy(MissionHarness& mission, double loss, const std::string& partition_file) {
  const std::string extra = "\n  test_loss_fraction: " + std::to_string(loss) +
                            (partition_file.empty() ? "" : "\n  test_partition_file: " + partition_file);
  mission.config().edit("usv_node.yaml", "  profile: loopback", "  profile: lossy_udp" + extra);
  mission.config().edit("uav_node.yaml", "  profile: loopback", "  profile: lossy_udp" + extra);
}

void expect_safe_arrival(const MissionHarness::Result& r) {
  EXPECT_TRUE(r.arrived) << r.outputs.at("usv_node");
  EXPECT_TRUE(r.figures.arrived);
  EXPECT_GT(r.figures.min_clearance_m, kHullHalfWidth_m) << "the hull touched an obstacle";
  for (const auto& [name, code] : r.exit_codes) EXPECT_EQ(code, 0) << name << ":\n" << r.outputs.at(name);
}

// Where the hull came closest to an obstacle, and when (record time).
void print_closest_approach(const MissionHarness::Result& r) {
  double best = 1e9, at = 0.0, bx = 0.0, by = 0.0;
  const double t0 = r.log.vessel.empty() ? 0.0 : r.log.vessel.front().t_s;
  for (const auto& v : r.log.vessel) {
    const double d =
        r.scenario.world.at(v.t_s - r.log.world_time_offset_s).distance_to_obstacles(Eigen::Vector2d(v.x_m, v.y_m));
    if (d < best) {
      best = d;
      at = v.t_s - t0;
      bx = v.x_m;
      by = v.y_m;
    }
  }
  std::printf("closest approach %.2f m at %.1f s after the first state, at (%.1f, %.1f) m\n", best, at, bx, by);
}

void report(const char* what, const MissionHarness::Result& r) {
  print_closest_approach(r);
  std::printf("%s: arrived %s, mission time %.1f s, length %.1f m, RMSE %.3f m, max %.3f m, min clearance %.2f m\n",
              what, r.figures.arrived ? "yes" : "no", r.figures.mission_time_s, r.figures.metrics.length_m,
              r.figures.metrics.tracking_rmse_m, r.figures.metrics.tracking_max_m, r.figures.min_clearance_m);
}

class NetworkFaults : public ::testing::TestWithParam<double> {};

TEST_P(NetworkFaults, TheMissionCompletesWhenThisShareOfTheVehiclesDatagramsIsLost) {
  const double loss = GetParam();
  MissionHarness mission("paper", /*lockstep=*/false);
  make_vehicles_lossy(mission, loss, "");
  mission.start();
  EXPECT_TRUE(mission.wait_for_arrival(150s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  report(("loss " + std::to_string(static_cast<int>(loss * 100)) + " %").c_str(), r);
  expect_safe_arrival(r);
}

INSTANTIATE_TEST_SUITE_P(Loss, NetworkFaults, ::testing::Values(0.2, 0.3), [](const auto& case_info) {
  return std::to_string(static_cast<int>(case_info.param * 100)) + "Percent";
});

// Everything the vehicles send is lost for kPartitionS mid-mission: the
// vessel's watchdog zeroes its thrust after 0.5 s and it drifts; when the
// link is back, usv_node's reference waits for the hull and a replan takes
// it on from where it drifted to.
constexpr double kPartitionS = 2.0;
TEST(NetworkPartition, ATwoSecondPartitionMidMissionDelaysButDoesNotStopTheMission) {
  const std::string cut = temp_path("partition");
  MissionHarness mission("paper", /*lockstep=*/false);
  make_vehicles_lossy(mission, 0.0, cut);
  const auto started = std::chrono::steady_clock::now();
  mission.start();
  ASSERT_NE(mission.wait_for("usv_node", "state: tracking", 60s), std::string::npos) << mission.output("usv_node");
  std::this_thread::sleep_for(5s);
  std::printf("partition from %.1f s after the start\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  std::ofstream(cut) << "cut\n";
  std::this_thread::sleep_for(std::chrono::duration<double>(kPartitionS));
  std::filesystem::remove(cut);
  EXPECT_TRUE(mission.wait_for_arrival(120s)) << mission.output("usv_node");
  const MissionHarness::Result r = mission.finish();
  report("partition 2 s", r);
  expect_safe_arrival(r);
  EXPECT_NE(r.outputs.at("sim_node").find("watchdog: no fresh ThrusterCommand"), std::string::npos)
      << "the partition cut the commands: the vessel's watchdog stopped it";
}

}  // namespace
}  // namespace tandem::testing
