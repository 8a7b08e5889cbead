// A scenario: the area, the obstacles, where the USV starts and where it must
// go, and the weather. Loaded from YAML under config/scenarios/.
#pragma once

#include <cstdint>
#include <string>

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
  double cruise_speed_mps = 1.6;
};

// Blocks scattered at random (seeded), kept clear of start and goal.
struct RandomBlocks {
  int count = 0;
  double size_min_m = 3.0;
  double size_max_m = 10.0;
  double height_min_m = 1.0;
  double height_max_m = 6.0;
  double keep_clear_m = 8.0;   // around start and goal
  double margin_m = 2.0;       // from the area's edges
};

struct Scenario {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;      // disturbances, random blocks, and the sensors' noise
  World world;
  Pose2 start;
  ScenarioGoal goal;
  DisturbanceConfig disturbances;
  RandomBlocks random_blocks;
};

// Loads, validates and (for random_blocks) generates. Throws core::ConfigError
// naming the file, the key and what was expected.
Scenario load_scenario(const std::string& path);
// Reads a scenario from an open reader (the caller calls finish()).
Scenario read_scenario(core::ConfigReader& reader);

// Adds `blocks.count` random blocks to `scenario.world` (deterministic in seed).
void generate_random_blocks(Scenario& scenario, const RandomBlocks& blocks, std::uint64_t seed);

}  // namespace tandem::sim
