#include "sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/core/config_reader.hpp"

namespace tandem::sim {
namespace {

const char* kScenarios[] = {"paper", "paper_long", "sparse_blocks", "dense_blocks",
                            "narrow_channel", "harbour", "crossing_vessels", "random"};

std::string scenario_path(const std::string& name) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

TEST(Scenario, EveryShippedScenarioLoadsWithStartAndGoalOnOpenWater) {
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(scenario_path(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.world.obstacles.empty());
    const auto t0 = s.world.at(0.0);
    EXPECT_EQ(t0.obstacle_at(Eigen::Vector2d(s.start.x_m, s.start.y_m)), -1);
    EXPECT_EQ(t0.obstacle_at(Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m)), -1);
    EXPECT_TRUE(s.world.area.contains(Eigen::Vector2d(s.goal.pose.x_m, s.goal.pose.y_m)));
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
  EXPECT_GE(t0.distance_to_obstacles(Eigen::Vector2d(a.start.x_m, a.start.y_m)),
            a.random_blocks.keep_clear_m - 1e-9);
}

TEST(Scenario, MovingVesselsHaveTracks) {
  const Scenario s = load_scenario(scenario_path("crossing_vessels"));
  int moving = 0;
  for (const auto& o : s.world.obstacles) moving += o.moving();
  EXPECT_EQ(moving, 3);
  EXPECT_NE(s.world.at(0.0).prisms()[0].vertices_m, s.world.at(10.0).prisms()[0].vertices_m);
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
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {centre_m: [50, 20], size_m: [2]}\n")
                .find("key 'obstacles[0].size_m'"),
            std::string::npos);
  EXPECT_NE(load_error(kHead + "obstacles:\n  - {polygon_m: [[1, 2], [3, 4]]}\n")
                .find("at least 3 points"),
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

}  // namespace
}  // namespace tandem::sim
