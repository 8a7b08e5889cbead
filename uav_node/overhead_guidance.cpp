#include "uav_node/overhead_guidance.hpp"

#include <cmath>

namespace tandem::uav {

UavTarget overhead_target(const OverheadGuidanceConfig& config, const Eigen::Vector2d& vessel_xy_m,
                          double vessel_psi_rad, const Eigen::Vector2d& vessel_velocity_ne_mps) {
  const Eigen::Vector2d ahead(std::cos(vessel_psi_rad), std::sin(vessel_psi_rad));
  const Eigen::Vector2d xy = vessel_xy_m + config.lead_distance_m * ahead;
  UavTarget target;
  target.position_ned_m = Eigen::Vector3d(xy.x(), xy.y(), -config.altitude_m);
  target.velocity_ff_ned_mps =
      Eigen::Vector3d(vessel_velocity_ne_mps.x(), vessel_velocity_ne_mps.y(), 0.0);
  target.yaw_rad = vessel_psi_rad;
  return target;
}

}  // namespace tandem::uav
