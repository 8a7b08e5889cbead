// The hull as the map, the planner, the optimiser and the checks see it: a
// disc round the hull's centre of radius half-width + safety margin. One
// value, read once (the planning section of usv_node.yaml) and handed to
// every user, so they can never disagree about how close is too close.
#pragma once

#include <stdexcept>
#include <string>

#include "shared/core/config_reader.hpp"

namespace tandem::core {

struct HullFootprint {
  double half_width_m = 0.54;    // half the Otter's beam of 1.08 m (docs/hull_model.md)
  double safety_margin_m = 1.0;  // clearance kept beyond the half-width
  // The radius obstacles are inflated by: closer than this is a collision
  // for the planner and the optimiser.
  double inflation_radius_m() const { return half_width_m + safety_margin_m; }
};

// The accepted ranges: wide enough for any hull Tandem may steer, narrow
// enough to catch a unit mistake (a width in centimetres).
inline constexpr double kMinHalfWidthM = 0.01;
inline constexpr double kMaxHalfWidthM = 20.0;
inline constexpr double kMaxSafetyMarginM = 50.0;

// Reads hull_half_width_m and safety_margin_m from `reader`'s mapping; a
// value out of its range is a ConfigError naming file and key.
inline void read_hull_footprint(ConfigReader& reader, HullFootprint& footprint) {
  reader.read("hull_half_width_m", footprint.half_width_m, in_range(kMinHalfWidthM, kMaxHalfWidthM));
  reader.read("safety_margin_m", footprint.safety_margin_m, in_range(0.0, kMaxSafetyMarginM));
}

// The same ranges for a footprint built in code: std::invalid_argument.
inline void validate(const HullFootprint& footprint) {
  if (!(footprint.half_width_m >= kMinHalfWidthM && footprint.half_width_m <= kMaxHalfWidthM)) {
    throw std::invalid_argument("hull_half_width_m must be in [0.01, 20] m");
  }
  if (!(footprint.safety_margin_m >= 0.0 && footprint.safety_margin_m <= kMaxSafetyMarginM)) {
    throw std::invalid_argument("safety_margin_m must be in [0, 50] m");
  }
}

}  // namespace tandem::core
