#include "usv_node/goal_seeking_controller.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::usv {

GoalSeekingController::GoalSeekingController(const core::OtterModel& model, const GoalSeekingConfig& config)
    : model_(model), config_(config) {}

bool GoalSeekingController::arrived(const core::HullState& x, const GoalSeekingTarget& target) {
  return std::hypot(target.x_m - x[0], target.y_m - x[1]) < target.tolerance_m;
}

core::HullControl GoalSeekingController::command(const core::HullState& x, const GoalSeekingTarget& target) const {
  if (arrived(x, target)) return core::HullControl::Zero();
  const double dx = target.x_m - x[0];
  const double dy = target.y_m - x[1];
  const double distance = std::hypot(dx, dy);
  const double heading_error = std::remainder(std::atan2(dy, dx) - x[2], 2.0 * M_PI);

  // Speed reference: cruise, ramped down near the goal and while the bow
  // points well away from it (an Otter cannot go sideways).
  const double ramp = std::clamp(distance / config_.slowdown_distance_m, 0.0, 1.0);
  const double alignment =
      std::clamp(1.0 - std::abs(heading_error) / config_.max_heading_error_for_speed_rad, 0.0, 1.0);
  const double u_ref = target.cruise_speed_mps * ramp * alignment;

  // Surge: the linear damping's steady-state force plus a proportional term.
  const double d_u = model_.params().linear_damping[0];
  const double tau_u = d_u * u_ref + config_.speed_gain_ns_per_m * (u_ref - x[3]);
  const double tau_r = config_.heading_gain_nm_per_rad * heading_error - config_.yaw_rate_damping_nms * x[5];
  return model_.saturate(core::HullControl(tau_u, tau_r));
}

}  // namespace tandem::usv
