// A scenario: the area, the obstacles, where the USV starts and where it must
// go, and the weather. Loaded from YAML under config/scenarios/.
//
// Events on the simulation clock (seconds since the scenario started): an
// obstacle may appear (appears_at_s) or disappear (disappears_at_s), and the
// goal may change (goal_changes:, each {at_s, x_m, y_m} plus, optionally,
// psi_rad, heading_free, tolerance_m and cruise_speed_mps, which default to
// the scenario's goal). at_s >= 0 and increasing; each point inside the area
// and, at its at_s, on open water.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/disturbances.hpp"
#include "sim/world.hpp"

namespace tandem::core {
class ConfigReader;
}

namespace tandem::sim {

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double psi_rad = 0.0;
};

struct ScenarioGoal {
  Pose2 pose;
  bool heading_free = true;
  double tolerance_m = 2.0;
  double cruise_speed_mps = 0.0;  // the speed asked for; 0: the USV's configured default
};

// The goal becomes `goal` at `at_s` (simulation time).
struct ScenarioGoalChange {
  double at_s = 0.0;
  ScenarioGoal goal;
};

// Blocks scattered at random (seeded), kept clear of start and goal.
struct RandomBlocks {
  int count = 0;
  double size_min_m = 3.0;
  double size_max_m = 10.0;
  double height_min_m = 1.0;
  double height_max_m = 6.0;
  double keep_clear_m = 8.0;  // around start and goal
  double margin_m = 2.0;      // from the area's edges
};

struct Scenario {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;  // disturbances, random blocks, and the sensors' noise
  World world;
  Pose2 start;
  ScenarioGoal goal;
  std::vector<ScenarioGoalChange> goal_changes;  // at_s increasing
  DisturbanceConfig disturbances;
  RandomBlocks random_blocks;
};

// Loads, validates and (for random_blocks) generates. Throws core::ConfigError
// naming the file, the key and what was expected.
Scenario load_scenario(const std::string& path);
// Reads a scenario from an open reader (the caller calls finish()).
Scenario read_scenario(core::ConfigReader& reader);
// Reads a scenario file's `disturbances` section (current, wind, waves) into
// `d`; absent keys keep their value.
void read_disturbances(core::ConfigReader& section, DisturbanceConfig& d);

// Hands out a scenario's goal changes in order as the simulation time passes
// their at_s. The scenario's own goal is goal 1, the changes goals 2, 3, ...
class GoalChangeSchedule {
 public:
  struct Due {
    std::uint32_t goal_id = 0;
    ScenarioGoalChange change;
  };
  explicit GoalChangeSchedule(std::vector<ScenarioGoalChange> changes) : changes_(std::move(changes)) {}
  // The next change with at_s <= t_s not handed out yet; nullopt when none is due.
  std::optional<Due> next_due(double t_s);
  std::size_t remaining() const { return changes_.size() - next_; }

 private:
  std::vector<ScenarioGoalChange> changes_;
  std::size_t next_ = 0;
};

// Adds `blocks.count` random blocks to `scenario.world` (deterministic in seed).
void generate_random_blocks(Scenario& scenario, const RandomBlocks& blocks, std::uint64_t seed);

}  // namespace tandem::sim
