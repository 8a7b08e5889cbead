#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <vector>

#include "shared/core/config_reader.hpp"

namespace tandem::sim {
namespace {

const char* kScenarios[] = {"paper",   "paper_long",       "sparse_blocks", "dense_blocks",      "narrow_channel",
                            "harbour", "crossing_vessels", "random",        "paper_goal_change", "paper_popup"};

std::string scenario_path(const std::string& name) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

// Every file of config/scenarios/ (these at least).
std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(TANDEM_SOURCE_DIR) + "/config/scenarios")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Scenario, EveryShippedScenarioLoadsWithStartAndGoalOnOpenWater) {
  const std::vector<std::string> names = shipped_scenarios();
  for (const char* name : kScenarios) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(scenario_path(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.world.obstacles.empty());
    const auto t0 = s.world.at(0.0);
    EXPECT_EQ(t0.obstacle_at(Eigen::Vector2d(s.start.x_m, s.start.y_m)), -1);
    EXPECT_EQ(t0.obstacle_at(Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m)), -1);
    EXPECT_TRUE(s.world.area.contains(Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m)));
    for (const ScenarioGoalChange& c : s.goal_changes) {
      const Eigen::Vector2d p(c.goal.pose.x_m, c.goal.pose.y_m);
      EXPECT_TRUE(s.world.area.contains(p));
      EXPECT_EQ(s.world.at(c.at_s).obstacle_at(p), -1);
    }
  }
}

TEST(Scenario, PaperScenarioIsTheSeedsSetting) {
  const Scenario s = load_scenario(scenario_path("paper"));
  EXPECT_EQ(s.world.area.x_max_m - s.world.area.x_min_m, 200.0);
  EXPECT_EQ(s.world.area.y_max_m - s.world.area.y_min_m, 100.0);
  const double crossing = std::hypot(s.goal.pose.x_m - s.start.x_m, s.goal.pose.y_m - s.start.y_m);
  EXPECT_NEAR(crossing, 50.0, 5.0);
  EXPECT_GE(s.world.obstacles.size(), 30u);
}

TEST(Scenario, RandomBlocksAreSeededAndKeepClearOfStartAndGoal) {
  const Scenario a = load_scenario(scenario_path("random"));
  const Scenario b = load_scenario(scenario_path("random"));
  ASSERT_EQ(a.world.obstacles.size(), b.world.obstacles.size());
  EXPECT_EQ(a.world.obstacles.back().footprint_m, b.world.obstacles.back().footprint_m);
  Scenario c = a;
  c.world.obstacles.clear();
  generate_random_blocks(c, a.random_blocks, a.seed + 1);
  EXPECT_NE(c.world.obstacles.back().footprint_m, a.world.obstacles.back().footprint_m);
  const auto t0 = a.world.at(0.0);
  EXPECT_GE(t0.distance_to_obstacles(Eigen::Vector2d(a.start.x_m, a.start.y_m)), a.random_blocks.keep_clear_m - 1e-9);
}

TEST(Scenario, MovingVesselsHaveTracks) {
  const Scenario s = load_scenario(scenario_path("crossing_vessels"));
  int moving = 0;
  for (const auto& o : s.world.obstacles) moving += o.moving();
  EXPECT_EQ(moving, 3);
  EXPECT_NE(s.world.at(0.0).prisms()[0].vertices_m, s.world.at(10.0).prisms()[0].vertices_m);
}

// The distance between two footprints (0 when they overlap).
double footprint_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto* p : {&a, &b}) {
    const auto& from = *p;
    const auto& to = p == &a ? b : a;
    for (std::size_t i = 0; i < from.size(); ++i) {
      const Eigen::Vector2d e = from[(i + 1) % from.size()] - from[i];
      for (int k = 0; k <= 100; ++k) d = std::min(d, distance_to_polygon(to, from[i] + (k / 100.0) * e));
    }
  }
  return d;
}

TEST(Scenario, PaperPopupIsPaperWithABlockThatAppearsOnTheRoute) {
  const Scenario paper = load_scenario(scenario_path("paper"));
  const Scenario s = load_scenario(scenario_path("paper_popup"));
  ASSERT_EQ(s.world.obstacles.size(), paper.world.obstacles.size() + 1);
  int popup = -1;
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    if (!s.world.obstacles[i].always_present()) {
      EXPECT_EQ(popup, -1) << "one obstacle only appears later";
      popup = static_cast<int>(i);
    }
  }
  ASSERT_GE(popup, 0);
  const Obstacle& block = s.world.obstacles[static_cast<std::size_t>(popup)];
  EXPECT_EQ(block.kind, ObstacleKind::kBlock);
  EXPECT_NEAR(block.appears_at_s, 12.0, 1e-12);
  EXPECT_TRUE(std::isinf(block.disappears_at_s));
  EXPECT_NEAR(block.height_m, 2.5, 1e-12);
  // Everything else is paper's.
  EXPECT_EQ(s.seed, paper.seed);
  EXPECT_EQ(s.start.x_m, paper.start.x_m);
  EXPECT_EQ(s.goal.pose.x_m, paper.goal.pose.x_m);
  EXPECT_EQ(s.goal.pose.y_m, paper.goal.pose.y_m);
  for (std::size_t i = 0, j = 0; i < s.world.obstacles.size(); ++i) {
    if (static_cast<int>(i) == popup) continue;
    EXPECT_EQ(s.world.obstacles[i].footprint_m, paper.world.obstacles[j++].footprint_m);
  }
  // There from 12 s on, not before.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& v : block.footprint_m) centre += v / double(block.footprint_m.size());
  EXPECT_EQ(s.world.at(11.9).obstacle_at(centre), -1);
  EXPECT_EQ(s.world.at(12.0).obstacle_at(centre), popup);
  EXPECT_EQ(s.world.at(100.0).obstacle_at(centre), popup);
  // About 4 x 4 m, in open water: 6 m from every other footprint and from the goal.
  EXPECT_NEAR((block.footprint_m[0] - block.footprint_m[1]).norm(), 4.0, 1e-9);
  EXPECT_NEAR((block.footprint_m[1] - block.footprint_m[2]).norm(), 4.0, 1e-9);
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    if (static_cast<int>(i) == popup) continue;
    SCOPED_TRACE(s.world.obstacles[i].name);
    EXPECT_GE(footprint_distance(block.footprint_m, s.world.obstacles[i].footprint_m), 6.0);
  }
  EXPECT_GE(distance_to_polygon(block.footprint_m, Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m)), 6.0);
  // Ahead of the start, nearer the goal than the start.
  const Eigen::Vector2d start(s.start.x_m, s.start.y_m), goal(s.goal.pose.x_m, s.goal.pose.y_m);
  EXPECT_LT((centre - goal).norm(), (centre - start).norm());
}

TEST(Scenario, PaperGoalChangeMovesTheGoalToOpenWaterAt12s) {
  const Scenario s = load_scenario(scenario_path("paper_goal_change"));
  const Scenario paper = load_scenario(scenario_path("paper"));
  EXPECT_EQ(s.world.obstacles.size(), paper.world.obstacles.size());
  ASSERT_EQ(s.goal_changes.size(), 1u);
  const ScenarioGoalChange& c = s.goal_changes[0];
  EXPECT_NEAR(c.at_s, 12.0, 1e-12);
  const Eigen::Vector2d to(c.goal.pose.x_m, c.goal.pose.y_m);
  const Eigen::Vector2d first(s.goal.pose.x_m, s.goal.pose.y_m);
  EXPECT_TRUE(s.world.area.contains(to));
  EXPECT_GE((to - first).norm(), 15.0);
  EXPECT_LE((to - first).norm(), 25.0);
  EXPECT_GE(s.world.at(c.at_s).distance_to_obstacles(to), 8.0);
  EXPECT_GE(s.world.at(0.0).distance_to_obstacles(to), 8.0);
  // What the change leaves out is the scenario's goal's.
  EXPECT_EQ(c.goal.tolerance_m, s.goal.tolerance_m);
  EXPECT_EQ(c.goal.cruise_speed_mps, s.goal.cruise_speed_mps);
  EXPECT_EQ(c.goal.heading_free, s.goal.heading_free);
}

std::string load_error(const std::string& yaml) {
  try {
    auto r = core::ConfigReader::from_string(yaml, "bad.yaml");
    read_scenario(r);
    r.finish();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead =
    "name: t\narea: {x_min_m: 0, x_max_m: 100, y_min_m: 0, y_max_m: 50}\n"
    "start: {x_m: 5, y_m: 5}\ngoal: {x_m: 90, y_m: 40}\n";

TEST(Scenario, BrokenFilesAreClearErrorsNamingTheKey) {
  EXPECT_EQ(load_error(kHead), "");
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {kind: rock, centre_m: [50, 20], size_m: [2, 2]}\n")
                .find("key 'obstacles[0].kind': expected one of block, pier, shoreline, boat"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {centre_m: [50, 20], size_m: [2]}\n").find("key 'obstacles[0].size_m'"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {polygon_m: [[1, 2], [3, 4]]}\n").find("at least 3 points"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {centre_m: [5, 5], size_m: [4, 4]}\n")
                .find("key 'start.x_m': expected a start on open water"),
            std::string::npos);
  EXPECT_NE(load_error("name: t\narea: {x_min_m: 0, x_max_m: 100, y_min_m: 0, y_max_m: 50}\n"
                       "start: {x_m: 5, y_m: 5}\ngoal: {x_m: 190, y_m: 40}\n")
                .find("key 'goal.x_m': expected a goal inside the area"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + "disturbances: {wind: {mean_sped_mps: 3}}\n")
                .find("unknown key 'disturbances.wind.mean_sped_mps'"),
            std::string::npos);
  EXPECT_NE(load_error(kHead.substr(0, kHead.find("start")) + "goal: {x_m: 90, y_m: 40}\n")
                .find("key 'start.x_m' is missing"),
            std::string::npos);
}

Scenario load(const std::string& yaml) {
  auto r = core::ConfigReader::from_string(yaml, "test.yaml");
  Scenario s = read_scenario(r);
  r.finish();
  return s;
}

TEST(Scenario, ObstaclesReadWhenTheyAppearAndDisappear) {
  const Scenario s = load(kHead +
                          "obstacles:\n"
                          "  - {centre_m: [50, 20], size_m: [2, 2]}\n"
                          "  - {centre_m: [60, 20], size_m: [2, 2], appears_at_s: 12.5}\n"
                          "  - {centre_m: [70, 20], size_m: [2, 2], disappears_at_s: 30}\n"
                          "  - {kind: pier, centre_m: [80, 20], size_m: [2, 2], appears_at_s: 0, disappears_at_s: 4}\n"
                          "  - {kind: boat, size_m: [3, 1], path_m: [[20, 30], [40, 30]], speed_mps: 1,\n"
                          "     appears_at_s: 3}\n"
                          "  - {kind: shoreline, polygon_m: [[0, 45], [100, 45], [100, 50]], disappears_at_s: 1}\n");
  ASSERT_EQ(s.world.obstacles.size(), 6u);
  EXPECT_TRUE(s.world.obstacles[0].always_present());
  EXPECT_EQ(s.world.obstacles[1].appears_at_s, 12.5);
  EXPECT_TRUE(std::isinf(s.world.obstacles[1].disappears_at_s));
  EXPECT_EQ(s.world.obstacles[2].disappears_at_s, 30.0);
  EXPECT_EQ(s.world.obstacles[3].appears_at_s, 0.0);
  EXPECT_EQ(s.world.obstacles[4].appears_at_s, 3.0);
  EXPECT_EQ(s.world.obstacles[5].disappears_at_s, 1.0);
  auto present = [&](double t) {
    std::set<int> ids;
    const WorldSnapshot snap = s.world.at(t);
    for (const auto& p : snap.prisms()) ids.insert(p.obstacle);
    return ids;
  };
  EXPECT_EQ(present(0.0), (std::set<int>{0, 2, 3, 5}));
  EXPECT_EQ(present(3.5), (std::set<int>{0, 2, 3, 4}));
  EXPECT_EQ(present(12.5), (std::set<int>{0, 1, 2, 4}));
  EXPECT_EQ(present(30.0), (std::set<int>{0, 1, 4}));
}

TEST(Scenario, GoalChangesDefaultToTheGoal) {
  const Scenario s = load(
      "name: t\narea: {x_min_m: 0, x_max_m: 100, y_min_m: 0, y_max_m: 50}\n"
      "start: {x_m: 5, y_m: 5}\n"
      "goal: {x_m: 90, y_m: 40, psi_rad: 0.5, heading_free: false, tolerance_m: 1.5, cruise_speed_mps: 1.2}\n"
      "goal_changes:\n"
      "  - {at_s: 0, x_m: 10, y_m: 40}\n"
      "  - {at_s: 12.5, x_m: 60, y_m: 10, psi_rad: -1, heading_free: true, tolerance_m: 3,\n"
      "     cruise_speed_mps: 2.0}\n");
  EXPECT_EQ(s.goal.pose.x_m, 90.0);  // the goal itself is untouched
  ASSERT_EQ(s.goal_changes.size(), 2u);
  const ScenarioGoalChange& a = s.goal_changes[0];
  EXPECT_EQ(a.at_s, 0.0);
  EXPECT_EQ(a.goal.pose.x_m, 10.0);
  EXPECT_EQ(a.goal.pose.y_m, 40.0);
  EXPECT_EQ(a.goal.pose.psi_rad, 0.5);
  EXPECT_FALSE(a.goal.heading_free);
  EXPECT_EQ(a.goal.tolerance_m, 1.5);
  EXPECT_EQ(a.goal.cruise_speed_mps, 1.2);
  const ScenarioGoalChange& b = s.goal_changes[1];
  EXPECT_EQ(b.at_s, 12.5);
  EXPECT_EQ(b.goal.pose.x_m, 60.0);
  EXPECT_EQ(b.goal.pose.psi_rad, -1.0);
  EXPECT_TRUE(b.goal.heading_free);
  EXPECT_EQ(b.goal.tolerance_m, 3.0);
  EXPECT_EQ(b.goal.cruise_speed_mps, 2.0);
  EXPECT_TRUE(load(kHead).goal_changes.empty());
}

TEST(Scenario, GoalChangeScheduleHandsOutEachChangeOnceWhenItsTimeHasCome) {
  std::vector<ScenarioGoalChange> changes(3);
  changes[0].at_s = 0.0;
  changes[1].at_s = 12.0;
  changes[1].goal.pose.x_m = 7.0;
  changes[2].at_s = 12.05;
  GoalChangeSchedule schedule(changes);
  EXPECT_EQ(schedule.remaining(), 3u);
  auto first = schedule.next_due(0.0);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->goal_id, 2u);
  EXPECT_FALSE(schedule.next_due(0.0));
  EXPECT_FALSE(schedule.next_due(11.95));
  // 12 s reached within rounding (steps of 0.05 s add up to a hair under 12).
  double t = 0.0;
  for (int i = 0; i < 240; ++i) t += 0.05;
  auto second = schedule.next_due(t);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->goal_id, 3u);
  EXPECT_EQ(second->change.goal.pose.x_m, 7.0);
  EXPECT_FALSE(schedule.next_due(t));
  // A late step hands out all that are due, in order.
  GoalChangeSchedule late(changes);
  std::vector<std::uint32_t> ids;
  while (auto due = late.next_due(20.0)) ids.push_back(due->goal_id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{2, 3, 4}));
  EXPECT_EQ(late.remaining(), 0u);
  EXPECT_FALSE(late.next_due(1e9));
}

TEST(Scenario, BadEventsAreClearErrorsNamingTheKey) {
  const std::string block = "obstacles:\n  - {centre_m: [50, 20], size_m: [2, 2], ";
  EXPECT_NE(load_error(kHead + block + "appears_at_s: -1}\n")
                .find("bad.yaml:6: key 'obstacles[0].appears_at_s': expected a number >= 0, got '-1'"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + block + "disappears_at_s: 0}\n")
                .find("key 'obstacles[0].disappears_at_s': expected a positive number"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + block + "appears_at_s: 10, disappears_at_s: 5}\n")
                .find("key 'obstacles[0].disappears_at_s': expected a time after appears_at_s (10 s), got '5'"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + block + "appears_at_s: 10, disappears_at_s: 10}\n")
                .find("key 'obstacles[0].disappears_at_s': expected a time after appears_at_s"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + block + "appears_at: 10}\n").find("unknown key 'obstacles[0].appears_at'"),
            std::string::npos);

  const std::string changes = kHead + "goal_changes:\n";
  EXPECT_NE(load_error(changes + "  - {at_s: -0.5, x_m: 10, y_m: 10}\n")
                .find("key 'goal_changes[0].at_s': expected a number >= 0, got '-0.5'"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 12, x_m: 10, y_m: 10}\n  - {at_s: 8, x_m: 20, y_m: 10}\n")
                .find("key 'goal_changes[1].at_s': expected a time after the previous goal change's (12 s), got '8'"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 12, x_m: 10, y_m: 10}\n  - {at_s: 12, x_m: 20, y_m: 10}\n")
                .find("key 'goal_changes[1].at_s': expected a time after the previous goal change's"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 12, x_m: 150, y_m: 10}\n")
                .find("key 'goal_changes[0].x_m': expected a goal inside the area, got '150'"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 12, x_m: 50, y_m: -3}\n")
                .find("key 'goal_changes[0].x_m': expected a goal inside the area"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 12, y_m: 10}\n").find("key 'goal_changes[0].x_m' is missing"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {x_m: 10, y_m: 10}\n").find("key 'goal_changes[0].at_s' is missing"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 1, x_m: 10, y_m: 10, tolerance_m: 0}\n")
                .find("key 'goal_changes[0].tolerance_m': expected a number in"),
            std::string::npos);
  EXPECT_NE(load_error(changes + "  - {at_s: 1, x_m: 10, y_m: 10, tolerance: 3}\n")
                .find("unknown key 'goal_changes[0].tolerance'"),
            std::string::npos);
  // Sent into an obstacle that is there at that time (but not into one that has gone).
  const std::string wall = "obstacles:\n  - {centre_m: [50, 25], size_m: [4, 4], disappears_at_s: 20}\n";
  EXPECT_NE(load_error(changes + "  - {at_s: 12, x_m: 50, y_m: 25}\n" + wall)
                .find("key 'goal_changes[0].x_m': expected a goal on open water at its at_s"),
            std::string::npos);
  EXPECT_EQ(load_error(changes + "  - {at_s: 20, x_m: 50, y_m: 25}\n" + wall), "");
  EXPECT_NE(load_error(kHead + "goal_changes: {at_s: 1}\n").find("key 'goal_changes': expected a list of mappings"),
            std::string::npos);
}

}  // namespace
}  // namespace tandem::sim
