// The simulated multirotor: a point mass under a cascaded position /
// velocity controller like an autopilot's (PX4's multicopter position
// control in spirit), with speed and acceleration limits, a yaw-rate limit,
// and an attitude that follows the commanded acceleration (a multirotor tilts
// to accelerate) plus a seeded sway, so the camera is never perfectly nadir.
//
// World NED (z down). The body frame is FRD; the camera hangs below looking
// down (see camera_mount()).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>

namespace tandem::sim {

struct UavPlantConfig {
  double position_gain_per_s = 1.0;  // velocity command per metre of position error
  double velocity_gain_per_s = 2.5;  // acceleration command per m/s of velocity error
  double max_horizontal_speed_mps = 10.0;
  double max_vertical_speed_mps = 3.0;
  double max_acceleration_mps2 = 4.0;
  double max_yaw_rate_radps = 1.0;
  double yaw_gain_per_s = 2.0;
  double sway_stddev_rad = 0.03;  // roll / pitch disturbance (gusts, vibration)
  double sway_time_constant_s = 1.5;
  double internal_step_s = 0.01;
  Eigen::Vector3d initial_position_ned_m = Eigen::Vector3d(0.0, 0.0, -30.0);
  double initial_yaw_rad = 0.0;
  double battery_endurance_s = 1800.0;  // full to empty at hover
};

struct UavSetpointCommand {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ff_ned_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

class UavPlant {
 public:
  UavPlant(const UavPlantConfig& config, std::uint64_t seed);

  void set_setpoint(const UavSetpointCommand& setpoint);
  // Holds position where it is (no setpoint yet).
  void hold();
  void advance(double duration_s);

  const Eigen::Vector3d& position_ned_m() const { return position_; }
  const Eigen::Vector3d& velocity_ned_mps() const { return velocity_; }
  double yaw_rad() const { return yaw_; }
  // Body (FRD) to world (NED).
  Eigen::Quaterniond attitude() const;
  Eigen::Vector3d angular_rate_radps() const { return angular_rate_; }
  double battery_fraction() const;

  Eigen::Isometry3d T_world_body() const;

 private:
  UavPlantConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  UavSetpointCommand setpoint_;
  Eigen::Vector3d position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ = Eigen::Vector3d::Zero();
  double yaw_;
  double sway_roll_rad_ = 0.0;
  double sway_pitch_rad_ = 0.0;
  double roll_rad_ = 0.0;
  double pitch_rad_ = 0.0;
  Eigen::Vector3d angular_rate_ = Eigen::Vector3d::Zero();
  double time_s_ = 0.0;
  double carry_s_ = 0.0;
};

// The downward camera's pose on the UAV: camera x (image right) along body y
// (starboard), camera y (image down) along -body x (aft), camera z (optical
// axis) along body z (down). The image's top edge points forward.
Eigen::Isometry3d downward_camera_mount(const Eigen::Vector3d& offset_body_m = Eigen::Vector3d::Zero());

}  // namespace tandem::sim
