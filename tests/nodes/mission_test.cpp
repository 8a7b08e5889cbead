// Whole missions over DDS: sim_node, uav_node and usv_node as three
// processes on loopback (lockstep, so a loaded machine only makes them
// slower, not different), with the recorder writing the record the report
// is computed from. The default scenario and one with crossing vessels are
// sailed to the goal without collision, an obstacle that appears on the path
// mid-mission makes the USV replan around it, a goal changed mid-mission is
// reached, and the default mission's figures match the in-process runner's.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <thread>

#include "sim/scenario.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/dds_test_env.hpp"
#include "tests/support/temp_config.hpp"
#include "tools/mission_report.hpp"
#include "tools/mission_runner.hpp"

namespace tandem::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kHullHalfWidth_m = 0.54;  // the Otter's beam / 2: less clearance than this is a collision

struct Mission {
  sim::Scenario scenario;
  report::MissionLog log;
  report::MissionFigures figures;
  std::string usv_log;
  std::string bridge_log;  // otter_bridge's, when it sailed through it
  std::string px4_log;     // px4_bridge's, when the UAV flew through it
  bool arrived = false;
  double final_distance_m = 1e9;  // from the last goal
};

enum class Vessel {
  kDds,  // sim_node's vessel topics, in lockstep
  // The hardware's route, in real time: otter_bridge and sim_node's emulation
  // of the Otter's own interface, px4_bridge and its emulation of PX4's topics.
  kHardwareBridges,
};

// Sails `scenario` with the three nodes (in lockstep; in real time through
// the hardware bridges) until usv_node reports arrival (or `timeout`), then stops
// everything and reads the record.
Mission sail(const std::string& scenario, std::chrono::seconds timeout, Vessel vessel = Vessel::kDds) {
  DomainLease domain;
  TempConfigDir config;
  const bool bridge = vessel == Vessel::kHardwareBridges;
  if (bridge) {
    config.enable_otter_emulator();
    config.enable_px4_emulator();
    // PX4's origin where a drone's EKF would put it: not at the world's.
    config.edit("sim_node.yaml", "local_origin_in_world_m: [0.0, 0.0, 0.0]",
                "local_origin_in_world_m: [20.0, 45.0, 0.3]");
    config.edit("px4_bridge.yaml", "px4_origin_in_world_m: [0.0, 0.0, 0.0]",
                "px4_origin_in_world_m: [20.0, 45.0, 0.3]");
  } else {
    config.edit("sim_node.yaml", "  mode: realtime", "  mode: lockstep");
    config.edit("usv_node.yaml", "time_source: wall", "time_source: sim");
    config.edit("uav_node.yaml", "time_source: wall", "time_source: sim");
  }
  const std::string d = std::to_string(domain.id());
  const std::string record_dir = temp_path("record_" + scenario);
  Mission m;
  bool all_clean = true;
  {
    ChildProcess recorder({built_executable("tools/recorder"), "--out", record_dir, "--domain", d},
                          temp_path("recorder_" + scenario + ".log"));
    ChildProcess usv({built_executable("usv_node/usv_node"), "--config", config.path("usv_node.yaml"), "--domain", d},
                     temp_path("usv_" + scenario + ".log"));
    ChildProcess uav({built_executable("uav_node/uav_node"), "--config", config.path("uav_node.yaml"), "--domain", d},
                     temp_path("uav_" + scenario + ".log"));
    std::this_thread::sleep_for(1s);  // lockstep starts once the USV's reader is there
    ChildProcess sim({built_executable("sim/sim_node"), "--config", config.path("sim_node.yaml"), "--domain", d,
                      "--scenario", config.path("scenarios/" + scenario + ".yaml")},
                     temp_path("sim_" + scenario + ".log"));
    std::unique_ptr<ChildProcess> otter, px4;
    if (bridge) {
      px4 = std::make_unique<ChildProcess>(
          std::vector<std::string>{built_executable("bridges/px4/px4_bridge"), "--config",
                                   config.path("px4_bridge.yaml"), "--domain", d},
          temp_path("px4_bridge_" + scenario + ".log"));
      const auto port = emulated_otter_port(sim, 15s);
      EXPECT_TRUE(port) << sim.output();
      otter = std::make_unique<ChildProcess>(
          std::vector<std::string>{built_executable("bridges/otter/otter_bridge"), "--config",
                                   config.path("otter_bridge.yaml"), "--domain", d, "--port", port.value_or("1")},
          temp_path("otter_bridge_" + scenario + ".log"));
    }
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until && usv.output().find("state: arrived") == std::string::npos &&
           sim.running() && usv.running() && (!otter || otter->running()) && (!px4 || px4->running())) {
      std::this_thread::sleep_for(200ms);
    }
    m.arrived = usv.output().find("state: arrived") != std::string::npos;
    // The USV decides on its estimated state; the report on the true one,
    // a little behind: let the hull coast on into the goal's circle.
    if (m.arrived) std::this_thread::sleep_for(1500ms);
    // Each must exit with 0; one that does not (a crash) fails the test,
    // and its shared-memory files are cleaned up below.
    auto expect_clean_exit = [&all_clean](ChildProcess& p) {
      const auto code = p.wait(10s);
      EXPECT_EQ(code, std::optional<int>(0)) << p.output();
      if (code != std::optional<int>(0)) all_clean = false;
    };
    // The bridges first, as a vessel's computer stops them before the
    // vehicle's own interface goes away: the Otter's emulated interface
    // closing first would count as a drop in the bridge's summary.
    if (otter) {
      otter->signal(SIGTERM);
      expect_clean_exit(*otter);
      m.bridge_log = otter->output();
    }
    if (px4) {
      px4->signal(SIGTERM);
      expect_clean_exit(*px4);
      m.px4_log = px4->output();
    }
    // The rest all at once, as the demo stops them (the recorder writes on its stop).
    for (ChildProcess* p : {&sim, &uav, &usv, &recorder}) p->signal(SIGTERM);
    expect_clean_exit(sim);
    expect_clean_exit(uav);
    expect_clean_exit(usv);
    expect_clean_exit(recorder);
    m.usv_log = usv.output();
  }
  // Every process exited cleanly (above). Now and then, when the machine is
  // busy, Fast DDS still leaves a port's files of this domain behind after
  // such a stop; they belong to no process any more: report and remove them.
  const auto orphans = orphaned_shm_files();
  for (const auto& f : shm_port_files(domain.id())) {
    if (std::find(orphans.begin(), orphans.end(), f) == orphans.end()) {
      ADD_FAILURE() << f << " is still in use after every process stopped";
      continue;
    }
    std::printf("removing %s, left by Fast DDS after a clean stop\n", f.c_str());
    std::filesystem::remove("/dev/shm/" + f);
  }
  // A process that crashed (the test has failed already) leaves its
  // segments too: remove those no process holds, so later tests start clean.
  if (!all_clean) {
    for (const auto& f : orphaned_shm_files()) {
      std::printf("removing %s, left by a process that did not exit cleanly\n", f.c_str());
      std::filesystem::remove("/dev/shm/" + f);
    }
  }
  m.scenario = sim::load_scenario(config.path("scenarios/" + scenario + ".yaml"));
  m.log = report::read_mission_log(record_dir);
  std::filesystem::remove_all(record_dir);
  m.figures = report::compute_figures(report::report_inputs(m.log, m.scenario));
  const sim::ScenarioGoal& goal = report::final_goal(m.scenario);
  if (!m.log.vessel.empty()) {
    const auto& last = m.log.vessel.back();
    m.final_distance_m = std::hypot(last.x_m - goal.pose.x_m, last.y_m - goal.pose.y_m);
  }
  return m;
}

void expect_safe_arrival(const Mission& m) {
  EXPECT_TRUE(m.arrived) << m.usv_log;
  EXPECT_TRUE(m.figures.arrived);
  EXPECT_LT(m.final_distance_m, report::final_goal(m.scenario).tolerance_m + 0.5);
  EXPECT_GT(m.figures.min_clearance_m, kHullHalfWidth_m) << "the hull touched an obstacle";
  EXPECT_GE(m.figures.plans, 1);
  EXPECT_GT(m.figures.mapped_points, 0u) << "the UAV mapped nothing";
}

// The same paper mission in one process, measured by the same code: within
// noise, since over DDS the map arrives asynchronously (perception and
// planning run beside the vessel), so a replan can come a step earlier or
// later and, now and then, take the other way round a block.
void expect_the_in_process_runners_figures(const Mission& m) {
  runner::RunnerConfig config = runner::load_runner_config(
      std::string(TANDEM_SOURCE_DIR) + "/config", std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/paper.yaml");
  config.timeout_s = 120.0;
  const runner::RunResult r = runner::run_mission(config);
  ASSERT_TRUE(r.arrived);
  EXPECT_FALSE(r.collided);
  const report::MissionFigures f = report::compute_figures(report::report_inputs(r.log, config.sim.scenario));
  EXPECT_NEAR(m.figures.metrics.length_m, f.metrics.length_m, 0.2 * f.metrics.length_m);
  EXPECT_NEAR(m.figures.mission_time_s, f.mission_time_s, 0.25 * f.mission_time_s);
  EXPECT_NEAR(m.figures.metrics.mean_speed_mps, f.metrics.mean_speed_mps, 0.15);
  EXPECT_LT(f.metrics.tracking_rmse_m, 0.15);
}

TEST(Mission, DefaultScenarioOverDdsReachesTheGoalAndMatchesTheInProcessRunner) {
  const Mission m = sail("paper", 240s);
  expect_safe_arrival(m);
  EXPECT_LT(m.figures.metrics.tracking_rmse_m, 0.15);
  EXPECT_GT(m.figures.optimised_plans, 0);
  // The first plan was made on the UAV's map: the goal waits for it
  // ("state: waiting_for_map") unless a cloud came before the goal did.
  static const std::regex first_plan(R"(plan ([0-9]+) \([^)]+\): success)");
  std::smatch first;
  ASSERT_TRUE(std::regex_search(m.usv_log, first, first_plan)) << m.usv_log;
  EXPECT_NE(m.usv_log.find("plan " + first[1].str() + " in force: first command", first.position(0)), std::string::npos)
      << "the first plan had no obstacle cloud in its map\n"
      << m.usv_log;

  expect_the_in_process_runners_figures(m);
}

// The swap the hardware needs: the same mission with the vessel behind
// otter_bridge and the Otter's own interface, and the UAV behind px4_bridge
// and PX4's own DDS topics (both emulated by sim_node), instead of sim_node's
// vehicle topics; usv_node and uav_node are unchanged. Its figures match the
// in-process runner's as the lockstep mission's do.
TEST(Mission, ThroughTheOtterAndPx4BridgesMatchesTheDirectRun) {
  const Mission m = sail("paper", 150s, Vessel::kHardwareBridges);
  expect_safe_arrival(m);
  EXPECT_LT(m.figures.metrics.tracking_rmse_m, 0.15);
  EXPECT_NE(m.bridge_log.find("1 connects, 0 drops"), std::string::npos) << m.bridge_log;
  EXPECT_NE(m.bridge_log.find(", 0 rejected"), std::string::npos) << m.bridge_log;
  // The UAV flew in offboard from start to end, on odometry all accepted.
  EXPECT_NE(m.px4_log.find("(0 rejected)"), std::string::npos) << m.px4_log;
  EXPECT_NE(m.px4_log.find("entered offboard 1 times"), std::string::npos) << m.px4_log;
  EXPECT_EQ(m.px4_log.find("status: setpoints_stale"), std::string::npos) << m.px4_log;
  expect_the_in_process_runners_figures(m);
}

TEST(Mission, CrossingVesselsOverDdsAreAvoided) {
  const Mission m = sail("crossing_vessels", 300s);
  expect_safe_arrival(m);
  // usv_node's tracks and the simulator's truth reached the recorder; every
  // vessel the UAV saw has a confirmed moving track on it.
  ASSERT_FALSE(m.log.tracks.empty());
  ASSERT_FALSE(m.log.true_tracks.empty());
  std::map<std::uint32_t, int> matched;  // true vessel -> frames with a moving track within 3 m
  for (const auto& truth : m.log.true_tracks) {
    for (const auto& t : m.log.tracks) {
      if (std::abs(t.t_s - truth.t_s) > 0.06 || !t.confirmed || !t.moving) continue;
      if (std::hypot(t.x_m - truth.x_m, t.y_m - truth.y_m) < 3.0) {
        ++matched[truth.id];
        break;
      }
    }
  }
  EXPECT_GE(matched.size(), 2u) << "vessels tracked: " << matched.size();
  for (const auto& [id, frames] : matched) EXPECT_GE(frames, 10) << "vessel " << id;
}

TEST(Mission, AnObstacleAppearingOnThePathMakesTheUsvReplanAroundIt) {
  const Mission m = sail("paper_popup", 240s);
  expect_safe_arrival(m);
  // The block that appears mid-mission.
  const sim::Obstacle* block = nullptr;
  for (const auto& o : m.scenario.world.obstacles) {
    if (o.appears_at_s > 0.0) block = &o;
  }
  ASSERT_NE(block, nullptr);
  const double appears_s = block->appears_at_s;
  // Record times are the mission clock's: simulated time plus the offset.
  const double offset_s = m.log.world_time_offset_s;
  // The plan in force when it appeared (its tracked trajectory), and how
  // close the rest of it came to the block.
  const report::PlanRecord* in_force = nullptr;
  for (const auto& p : m.log.plans) {
    if (p.start_s - offset_s <= appears_s) in_force = &p;  // the last one, its optimised record when there is one
  }
  ASSERT_NE(in_force, nullptr);
  double closest_m = 1e9;
  for (const auto& q : in_force->points) {
    if (in_force->start_s - offset_s + q.t_s < appears_s) continue;
    closest_m = std::min(closest_m, sim::distance_to_polygon(block->footprint_m, {q.x_m, q.y_m}));
  }
  bool replanned = false;
  for (const auto& p : m.log.plans) {
    if (p.trigger == "obstacle on path" && p.start_s - offset_s > appears_s) replanned = true;
  }
  // The scenario puts the block on the way the USV usually sails; a run
  // whose map sent it another way round has nothing to replan for.
  const double inflation_m = 0.54 + 1.0;
  if (closest_m < inflation_m) {
    EXPECT_TRUE(replanned) << "the plan in force ran " << closest_m << " m from the block\n" << m.usv_log;
  } else {
    std::printf("the plan in force passed %.1f m from the block: no replan needed\n", closest_m);
  }
}

// The scenario's area (400 x 150 m) is larger than usv_node's configured map
// (200 x 100 m) and its goal outside it: the goal brings the area, the node
// maps it, and nothing is edited to sail there.
TEST(Mission, AnAreaLargerThanTheConfiguredMapIsSailedWithoutEditingAConfig) {
  const Mission m = sail("wide_area", 300s);
  expect_safe_arrival(m);
  EXPECT_NE(m.usv_log.find("operating area (0, 0) - (400, 150) m: the map is made anew"), std::string::npos)
      << m.usv_log;
  EXPECT_EQ(m.usv_log.find("refused goal"), std::string::npos) << m.usv_log;
}

// Boxed in at the start, with the default configuration: a wall across the
// bow 4 m ahead, and the closed end of a bay 8 m wide 5 m ahead; the cruise
// turn (6.7 m radius) cannot turn away in either. The search pivots or backs
// out, the trackers sail it, and the vessel arrives.
TEST(Mission, BoxedInStartsPivotOrBackOutAndArrive) {
  for (const char* scenario : {"wall_ahead", "narrow_bay"}) {
    SCOPED_TRACE(scenario);
    const Mission m = sail(scenario, 240s);
    expect_safe_arrival(m);
    // The plan's reason names them: "path found (...); with 1.0 m pivot".
    const std::size_t with = m.usv_log.find("); with ");
    ASSERT_NE(with, std::string::npos) << m.usv_log;
    const std::string named = m.usv_log.substr(with, 80);
    EXPECT_TRUE(named.find("pivot") != std::string::npos || named.find("astern") != std::string::npos ||
                named.find("slow turn") != std::string::npos)
        << named;
  }
}

TEST(Mission, AGoalChangedMidMissionIsReached) {
  const Mission m = sail("paper_goal_change", 240s);
  ASSERT_FALSE(m.scenario.goal_changes.empty());
  expect_safe_arrival(m);
  EXPECT_NE(m.usv_log.find("goal 2:"), std::string::npos) << m.usv_log;
  // The last plans serve the new goal: the final trajectory ends at it.
  ASSERT_FALSE(m.log.plans.empty());
  const auto& end = m.log.plans.back().points.back();
  const auto& goal = m.scenario.goal_changes.back().goal;
  EXPECT_LT(std::hypot(end.x_m - goal.pose.x_m, end.y_m - goal.pose.y_m), goal.tolerance_m);
}

}  // namespace
}  // namespace tandem::testing
