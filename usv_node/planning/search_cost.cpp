#include "usv_node/planning/search_cost.hpp"

#include <algorithm>

namespace tandem::usv {

double SearchCost::motion_cost(double length_m, double heading_rate_1pm, Direction direction, double min_clearance_m,
                               const MotionHistory& before) const {
  double factor = 1.0;
  if (heading_rate_1pm != 0.0) {
    factor += p_.turn;
    if (before.heading_rate_1pm * heading_rate_1pm < 0.0) factor += p_.turn_change;
  }
  if (direction == Direction::kReverse) factor += p_.reverse;
  factor += p_.clearance * std::max(0.0, 1.0 - min_clearance_m / p_.clearance_distance_m);
  double cost = length_m * factor;
  if (direction != before.direction) cost += p_.direction_change_m;
  return cost;
}

}  // namespace tandem::usv
