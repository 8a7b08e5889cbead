#include "usv_node/planning/search_cost.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

SearchCost::SearchCost(const PenaltyConfig& penalties, double planning_speed_mps, double reverse_speed_mps,
                       const std::array<double, kManoeuvreKinds>& energy_ratio)
    : p_(penalties), planning_speed_mps_(planning_speed_mps), reverse_speed_mps_(reverse_speed_mps) {
  for (int i = 0; i < kManoeuvreKinds; ++i) {
    const double ratio = i == static_cast<int>(Manoeuvre::kCruise) ? 1.0 : energy_ratio[static_cast<std::size_t>(i)];
    energy_excess_[static_cast<std::size_t>(i)] = p_.energy * std::max(0.0, ratio - 1.0);
  }
}

double SearchCost::speed_of(double speed_mps, Direction direction) const {
  const double named =
      speed_mps > 0.0 ? speed_mps : (direction == Direction::kForward ? planning_speed_mps_ : reverse_speed_mps_);
  return std::clamp(named, 1e-3, planning_speed_mps_);
}

double SearchCost::motion_cost(double length_m, double heading_rate_1pm, Direction direction, double min_clearance_m,
                               const MotionHistory& before, double speed_mps, Manoeuvre manoeuvre) const {
  double factor = 1.0;
  if (heading_rate_1pm != 0.0) {
    factor += p_.turn;
    if (before.heading_rate_1pm * heading_rate_1pm < 0.0) factor += p_.turn_change;
  }
  if (direction == Direction::kReverse) factor += p_.reverse;
  factor += energy_excess_[static_cast<std::size_t>(manoeuvre)];
  factor += p_.clearance * std::max(0.0, 1.0 - min_clearance_m / p_.clearance_distance_m);
  const double speed = speed_of(speed_mps, direction);
  double cost = length_m * factor * (planning_speed_mps_ / speed);
  if (direction != before.direction) {
    cost += p_.direction_change_m;  // through a stop: the speed change is in it
  } else {
    cost += p_.speed_change_m_per_mps * std::abs(speed - speed_of(before.speed_mps, before.direction));
  }
  return cost;
}

}  // namespace tandem::usv
