#include "usv_node/goal_arbiter.hpp"

#include "shared/core/stamp_check.hpp"

namespace tandem::usv {

GoalArbiter::GoalArbiter(GoalLimits limits, std::optional<StampedGoal> held)
    : limits_(limits), held_(std::move(held)) {}

bool same_area(const std::optional<OperatingArea>& a, const std::optional<OperatingArea>& b) {
  if (!a || !b) return !a && !b;
  return a->x_min_m == b->x_min_m && a->x_max_m == b->x_max_m && a->y_min_m == b->y_min_m && a->y_max_m == b->y_max_m;
}

GoalDecision GoalArbiter::offer(const StampedGoal& goal, std::int64_t now_ns) {
  if (held_ && held_->stamp_ns == goal.stamp_ns && same_request(held_->request, goal.request) &&
      same_area(held_->area, goal.area)) {
    return {GoalVerdict::kRepeat, nullptr};
  }
  if (const char* why = core::check_stamp(goal.stamp_ns, now_ns, limits_.max_age_s, limits_.max_future_s)) {
    return {GoalVerdict::kRefuse, why};
  }
  if (held_ && goal.stamp_ns <= held_->stamp_ns) return {GoalVerdict::kRefuse, "not_newer"};
  held_ = goal;
  return {GoalVerdict::kTake, nullptr};
}

const std::vector<std::string>& GoalArbiter::refusal_reasons() {
  static const std::vector<std::string> reasons = {"not_newer", "future", "stale"};
  return reasons;
}

}  // namespace tandem::usv
