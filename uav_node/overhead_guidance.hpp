// Where the UAV should fly so that its downward camera sees the water the
// vessel is about to sail, at a fixed altitude:
//  - with the USV's plan (corridor_target): over the plan, lead_distance_m
//    further along it than the point nearest the vessel (clamped at the
//    plan's end, the goal), yawed along the plan there, moving with the
//    vessel's speed along it; so in a turn the camera looks round the bend;
//  - without one (overhead_target): lead_distance_m ahead along the
//    vessel's heading.
// At 30 m the 640 x 480 camera (fx 500 px) covers about 38 m across and
// 29 m along the flight direction: with the default lead of 10 m, the view
// reaches about 25 m ahead of the vessel.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace tandem::uav {

struct OverheadGuidanceConfig {
  double altitude_m = 30.0;       // above the water
  double lead_distance_m = 10.0;  // ahead of the USV along its heading
  // The UAV's yaw from the course it flies (the USV's heading, or the
  // plan's): at pi/2 the downward camera's image width (its long side: x
  // points to the UAV's starboard at yaw 0) lies along the course, so the
  // camera sees further ahead and astern.
  double yaw_offset_rad = 0.0;
};

struct UavTarget {
  Eigen::Vector3d position_ned_m;  // z = -altitude (NED, down positive)
  Eigen::Vector3d velocity_ff_ned_mps;
  double yaw_rad;
};

// `vessel_xy_m`, `vessel_psi_rad`, `vessel_velocity_ne_mps`: the USV's
// position, heading and velocity over ground in the world plane.
UavTarget overhead_target(const OverheadGuidanceConfig& config, const Eigen::Vector2d& vessel_xy_m,
                          double vessel_psi_rad, const Eigen::Vector2d& vessel_velocity_ne_mps);

// `plan_xy_m`: the plan's positions in order (at least 2).
UavTarget corridor_target(const OverheadGuidanceConfig& config, const std::vector<Eigen::Vector2d>& plan_xy_m,
                          const Eigen::Vector2d& vessel_xy_m, const Eigen::Vector2d& vessel_velocity_ne_mps);

// Where uav_node flies: over the plan when there is one (`plan_xy_m`, at
// least 2 points; empty: none), else ahead along the vessel's heading.
// (u, v): the vessel's body-frame velocity over ground.
UavTarget guidance_target(const OverheadGuidanceConfig& config, const std::vector<Eigen::Vector2d>& plan_xy_m,
                          const Eigen::Vector2d& vessel_xy_m, double vessel_psi_rad, double u_mps, double v_mps);

}  // namespace tandem::uav
