#include "usv_node/goal_arbiter.hpp"

namespace tandem::usv {

GoalArbiter::GoalArbiter(GoalLimits limits, std::optional<StampedGoal> held)
    : limits_(limits), held_(std::move(held)) {}

GoalDecision GoalArbiter::offer(const StampedGoal& goal, std::int64_t now_ns) {
  if (held_ && held_->stamp_ns == goal.stamp_ns && same_request(held_->request, goal.request)) {
    return {GoalVerdict::kRepeat, nullptr};
  }
  // Compared as doubles: a stamp from a hostile peer may be any 64-bit value.
  const double age_s = (static_cast<double>(now_ns) - static_cast<double>(goal.stamp_ns)) * 1e-9;
  if (age_s < -limits_.max_future_s) return {GoalVerdict::kRefuse, "future"};
  if (limits_.max_age_s > 0.0 && age_s > limits_.max_age_s) return {GoalVerdict::kRefuse, "stale"};
  if (held_ && goal.stamp_ns <= held_->stamp_ns) return {GoalVerdict::kRefuse, "not_newer"};
  held_ = goal;
  return {GoalVerdict::kTake, nullptr};
}

const std::vector<std::string>& GoalArbiter::refusal_reasons() {
  static const std::vector<std::string> reasons = {"not_newer", "future", "stale"};
  return reasons;
}

}  // namespace tandem::usv
