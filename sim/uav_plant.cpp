#include "sim/uav_plant.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::sim {

namespace {
constexpr double kGravity = 9.81;

Eigen::Vector3d limit_norm(const Eigen::Vector3d& v, double max) {
  const double n = v.norm();
  return n > max ? Eigen::Vector3d(v * (max / n)) : v;
}
}  // namespace

UavPlant::UavPlant(const UavPlantConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed), position_(config.initial_position_ned_m), yaw_(config.initial_yaw_rad) {
  hold();
}

void UavPlant::set_setpoint(const UavSetpointCommand& setpoint) { setpoint_ = setpoint; }

void UavPlant::hold() {
  setpoint_.position_ned_m = position_;
  setpoint_.velocity_ff_ned_mps.setZero();
  setpoint_.yaw_rad = yaw_;
}

void UavPlant::advance(double duration_s) {
  carry_s_ += duration_s;
  const double h = config_.internal_step_s;
  const double sway_a = std::exp(-h / config_.sway_time_constant_s);
  const double sway_b = config_.sway_stddev_rad * std::sqrt(1.0 - sway_a * sway_a);
  while (carry_s_ >= h * (1.0 - 1e-6)) {
    // Position loop -> velocity command (limited horizontally and vertically).
    Eigen::Vector3d v_cmd =
        config_.position_gain_per_s * (setpoint_.position_ned_m - position_) + setpoint_.velocity_ff_ned_mps;
    Eigen::Vector2d v_xy = v_cmd.head<2>();
    if (v_xy.norm() > config_.max_horizontal_speed_mps) {
      v_xy *= config_.max_horizontal_speed_mps / v_xy.norm();
    }
    v_cmd.head<2>() = v_xy;
    v_cmd.z() = std::clamp(v_cmd.z(), -config_.max_vertical_speed_mps, config_.max_vertical_speed_mps);
    // Velocity loop -> acceleration command (limited).
    acceleration_ = limit_norm(config_.velocity_gain_per_s * (v_cmd - velocity_), config_.max_acceleration_mps2);
    velocity_ += acceleration_ * h;
    position_ += velocity_ * h;

    // Yaw towards its setpoint, rate limited.
    const double yaw_error = std::remainder(setpoint_.yaw_rad - yaw_, 2.0 * M_PI);
    const double yaw_rate =
        std::clamp(config_.yaw_gain_per_s * yaw_error, -config_.max_yaw_rate_radps, config_.max_yaw_rate_radps);
    yaw_ += yaw_rate * h;

    // Tilt: the thrust vector must supply the acceleration against gravity;
    // in the heading frame, pitch forward (negative) to accelerate forward.
    sway_roll_rad_ = sway_a * sway_roll_rad_ + sway_b * normal_(rng_);
    sway_pitch_rad_ = sway_a * sway_pitch_rad_ + sway_b * normal_(rng_);
    const double c = std::cos(yaw_), s = std::sin(yaw_);
    const double a_forward = c * acceleration_.x() + s * acceleration_.y();
    const double a_right = -s * acceleration_.x() + c * acceleration_.y();
    const double roll = std::atan2(a_right, kGravity) + sway_roll_rad_;
    const double pitch = -std::atan2(a_forward, kGravity) + sway_pitch_rad_;
    angular_rate_ = Eigen::Vector3d((roll - roll_rad_) / h, (pitch - pitch_rad_) / h, yaw_rate);
    roll_rad_ = roll;
    pitch_rad_ = pitch;

    time_s_ += h;
    carry_s_ -= h;
  }
}

Eigen::Quaterniond UavPlant::attitude() const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad_, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad_, Eigen::Vector3d::UnitX()));
}

double UavPlant::battery_fraction() const { return std::max(0.0, 1.0 - time_s_ / config_.battery_endurance_s); }

Eigen::Isometry3d UavPlant::T_world_body() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = attitude().toRotationMatrix();
  T.translation() = position_;
  return T;
}

Eigen::Isometry3d downward_camera_mount(const Eigen::Vector3d& offset_body_m) {
  Eigen::Matrix3d R;
  // columns: camera x, y, z expressed in the body frame
  R.col(0) = Eigen::Vector3d(0, 1, 0);
  R.col(1) = Eigen::Vector3d(-1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, 0, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = offset_body_m;
  return T;
}

}  // namespace tandem::sim
