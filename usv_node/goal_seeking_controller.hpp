// Direct goal seeking: point the bow at a target and hold a cruise speed,
// slowing down on arrival. It is the heading and speed loop of the
// path_follower tracker (PathFollower steers it at a point ahead on the
// path); without a plan usv_node commands zero thrust.
#pragma once

#include "shared/core/otter_model.hpp"

namespace tandem::usv {

struct GoalSeekingConfig {
  double heading_gain_nm_per_rad = 60.0;         // yaw moment per rad of heading error
  double yaw_rate_damping_nms = 40.0;            // yaw moment per rad/s of yaw rate
  double speed_gain_ns_per_m = 80.0;             // surge force per m/s of speed error
  double slowdown_distance_m = 10.0;             // speed ramps down linearly inside this
  double max_heading_error_for_speed_rad = 1.2;  // beyond this, turn first (speed -> 0)
};

struct GoalSeekingTarget {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 2.0;
  double cruise_speed_mps = 1.6;
};

class GoalSeekingController {
 public:
  GoalSeekingController(const core::OtterModel& model, const GoalSeekingConfig& config);

  // The command for state `x` (saturated to the propellers' limits); zero once arrived.
  core::HullControl command(const core::HullState& x, const GoalSeekingTarget& target) const;
  static bool arrived(const core::HullState& x, const GoalSeekingTarget& target);
  const GoalSeekingConfig& config() const { return config_; }

 private:
  const core::OtterModel& model_;
  GoalSeekingConfig config_;
};

}  // namespace tandem::usv
