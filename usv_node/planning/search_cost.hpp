// The cost the search minimises: the length of a motion, plus penalties for
// turning, for flipping the turn from one side to the other, for driving
// astern, for changing between ahead and astern, and for passing close to
// obstacles (PenaltyConfig). All penalties are >= 0: cost >= length.
#pragma once

#include "usv_node/planning/planner_config.hpp"
#include "usv_node/planning/planning_types.hpp"

namespace tandem::usv {

// What came before a motion, for the penalties that depend on it.
struct MotionHistory {
  double heading_rate_1pm = 0.0;
  Direction direction = Direction::kForward;
};

class SearchCost {
 public:
  explicit SearchCost(const PenaltyConfig& penalties) : p_(penalties) {}

  // Cost of a motion of length_m with that heading rate and direction whose
  // smallest clearance (distance - hull radius) is min_clearance_m.
  double motion_cost(double length_m, double heading_rate_1pm, Direction direction, double min_clearance_m,
                     const MotionHistory& before) const;

 private:
  PenaltyConfig p_;
};

}  // namespace tandem::usv
