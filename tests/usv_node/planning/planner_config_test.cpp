#include "usv_node/planning/planner_config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "shared/core/config_reader.hpp"

namespace tandem::usv {
namespace {

PlannerConfig read(const std::string& yaml) {
  auto reader = core::ConfigReader::from_string(yaml, "test.yaml");
  PlannerConfig config;
  read_planner_config(reader, config);
  reader.finish();
  return config;
}

TEST(PlannerConfig, DefaultsAreValid) {
  const PlannerConfig config;
  EXPECT_NO_THROW(validate(config));
  EXPECT_EQ(config.motion_model, MotionModelKind::kDubins);
  EXPECT_GE(config.lattice.heading_bins, 72);
  EXPECT_DOUBLE_EQ(config.footprint.inflation_radius_m(), 0.54 + 1.0);
  EXPECT_DOUBLE_EQ(config.trajectory.dt_s, 0.05);
}

TEST(PlannerConfig, ReadsEveryDocumentedKey) {
  const PlannerConfig c = read(R"(
planning_speed_mps: 1.8
motion_model: reeds_shepp
safety_margin_m: 0.8
time_budget_s: 0.2
turn: {yaw_moment_fraction: 0.9}
lattice: {heading_bins: 144, resolution_m: 0.4, step_length_m: 2.0, gentle_turns: false}
search: {heuristic_weight: 1.2, max_expansions: 1000, analytic_expansion_spacing_m: 5.0, shortcut_path: false}
penalties: {turn: 0.1, turn_change: 0.2, reverse: 2.0, direction_change_m: 5.0, clearance: 1.0, clearance_distance_m: 3.0}
heuristic: {resolution_m: 1.0, clearance_aware: false}
trajectory: {dt_s: 0.1, acceleration_fraction: 0.3, end_speed_mps: 0.5}
)");
  EXPECT_DOUBLE_EQ(c.planning_speed_mps, 1.8);
  EXPECT_EQ(c.motion_model, MotionModelKind::kReedsShepp);
  EXPECT_DOUBLE_EQ(c.footprint.safety_margin_m, 0.8);
  EXPECT_DOUBLE_EQ(c.time_budget_s, 0.2);
  EXPECT_DOUBLE_EQ(c.turn.yaw_moment_fraction, 0.9);
  EXPECT_EQ(c.lattice.heading_bins, 144);
  EXPECT_DOUBLE_EQ(c.lattice.resolution_m, 0.4);
  EXPECT_FALSE(c.lattice.gentle_turns);
  EXPECT_DOUBLE_EQ(c.search.heuristic_weight, 1.2);
  EXPECT_EQ(c.search.max_expansions, 1000);
  EXPECT_FALSE(c.search.shortcut_path);
  EXPECT_DOUBLE_EQ(c.penalties.turn, 0.1);
  EXPECT_DOUBLE_EQ(c.penalties.direction_change_m, 5.0);
  EXPECT_DOUBLE_EQ(c.penalties.clearance_distance_m, 3.0);
  EXPECT_DOUBLE_EQ(c.heuristic.resolution_m, 1.0);
  EXPECT_FALSE(c.heuristic.clearance_aware);
  EXPECT_DOUBLE_EQ(c.trajectory.dt_s, 0.1);
  EXPECT_DOUBLE_EQ(c.trajectory.end_speed_mps, 0.5);
}

TEST(PlannerConfig, AbsentKeysKeepTheirDefaults) {
  const PlannerConfig c = read("safety_margin_m: 2.0\n");
  const PlannerConfig d;
  EXPECT_DOUBLE_EQ(c.footprint.safety_margin_m, 2.0);
  EXPECT_DOUBLE_EQ(c.planning_speed_mps, d.planning_speed_mps);
  EXPECT_EQ(c.lattice.heading_bins, d.lattice.heading_bins);
}

TEST(PlannerConfig, ErrorsNameTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      read(yaml);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("lattice: {heading_bins: 36}\n").find("lattice.heading_bins"), std::string::npos);
  EXPECT_NE(message("motion_model: tank\n").find("motion_model"), std::string::npos);
  EXPECT_NE(message("planning_speed_mps: fast\n").find("planning_speed_mps"), std::string::npos);
  EXPECT_NE(message("penalties: {turn: -1}\n").find("penalties.turn"), std::string::npos);
  EXPECT_NE(message("trajectory: {end_speed_mps: 2.5}\n").find("trajectory.end_speed_mps"), std::string::npos);
  EXPECT_NE(message("lattice: {heading_bin: 72}\n").find("lattice.heading_bin"), std::string::npos);  // typo
}

TEST(PlannerConfig, ValidateRejectsOutOfRangeSettings) {
  PlannerConfig c;
  c.lattice.heading_bins = 36;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = PlannerConfig{};
  c.penalties.clearance = -0.1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = PlannerConfig{};
  c.search.heuristic_weight = 0.5;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

TEST(PlannerConfig, LoadsTheSectionOfAFile) {
  const std::string path = testing::TempDir() + "planner_config_test.yaml";
  {
    std::ofstream out(path);
    out << "node_name: usv_node\nplanning:\n  safety_margin_m: 1.5\n  lattice: {heading_bins: 96}\n";
  }
  const PlannerConfig c = load_planner_config(path, "planning");
  EXPECT_DOUBLE_EQ(c.footprint.safety_margin_m, 1.5);
  EXPECT_EQ(c.lattice.heading_bins, 96);
  std::remove(path.c_str());
  EXPECT_THROW(load_planner_config(path, "planning"), core::ConfigError);  // gone
}

}  // namespace
}  // namespace tandem::usv
