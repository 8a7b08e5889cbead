// Where the UAV should fly: above the USV, a lead distance ahead along its
// heading, at a fixed altitude, so the downward camera sees the water the
// vessel is about to sail.
#pragma once

#include <Eigen/Core>

namespace tandem::uav {

struct OverheadGuidanceConfig {
  double altitude_m = 30.0;     // above the water
  double lead_distance_m = 10.0;  // ahead of the USV along its heading
};

struct UavTarget {
  Eigen::Vector3d position_ned_m;   // z = -altitude (NED, down positive)
  Eigen::Vector3d velocity_ff_ned_mps;
  double yaw_rad;
};

// `vessel_xy_m`, `vessel_psi_rad`, `vessel_velocity_ne_mps`: the USV's
// position, heading and velocity over ground in the world plane.
UavTarget overhead_target(const OverheadGuidanceConfig& config, const Eigen::Vector2d& vessel_xy_m,
                          double vessel_psi_rad, const Eigen::Vector2d& vessel_velocity_ne_mps);

}  // namespace tandem::uav
