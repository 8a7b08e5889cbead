#include "uav_node/overhead_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::uav {

UavTarget overhead_target(const OverheadGuidanceConfig& config, const Eigen::Vector2d& vessel_xy_m,
                          double vessel_psi_rad, const Eigen::Vector2d& vessel_velocity_ne_mps) {
  const Eigen::Vector2d ahead(std::cos(vessel_psi_rad), std::sin(vessel_psi_rad));
  const Eigen::Vector2d xy = vessel_xy_m + config.lead_distance_m * ahead;
  UavTarget target;
  target.position_ned_m = Eigen::Vector3d(xy.x(), xy.y(), -config.altitude_m);
  target.velocity_ff_ned_mps = Eigen::Vector3d(vessel_velocity_ne_mps.x(), vessel_velocity_ne_mps.y(), 0.0);
  target.yaw_rad = std::remainder(vessel_psi_rad + config.yaw_offset_rad, 2.0 * M_PI);
  return target;
}

UavTarget corridor_target(const OverheadGuidanceConfig& config, const std::vector<Eigen::Vector2d>& plan,
                          const Eigen::Vector2d& vessel_xy_m, const Eigen::Vector2d& vessel_velocity_ne_mps) {
  // The plan point nearest the vessel, as an arc length along the plan.
  double best = std::numeric_limits<double>::infinity();
  double s_near = 0.0;
  double s = 0.0;
  for (std::size_t i = 1; i < plan.size(); ++i) {
    const Eigen::Vector2d ab = plan[i] - plan[i - 1];
    const double len = ab.norm();
    const double t = len > 0.0 ? std::clamp((vessel_xy_m - plan[i - 1]).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (vessel_xy_m - (plan[i - 1] + t * ab)).norm();
    if (d < best) {
      best = d;
      s_near = s + t * len;
    }
    s += len;
  }
  // lead_distance_m further along (clamped at the end).
  const double s_target = std::min(s, s_near + config.lead_distance_m);
  Eigen::Vector2d xy = plan.back();
  Eigen::Vector2d tangent = plan.back() - plan[plan.size() - 2];
  s = 0.0;
  for (std::size_t i = 1; i < plan.size(); ++i) {
    const Eigen::Vector2d ab = plan[i] - plan[i - 1];
    const double len = ab.norm();
    if (len > 0.0 && s + len >= s_target) {
      xy = plan[i - 1] + (s_target - s) / len * ab;
      tangent = ab;
      break;
    }
    s += len;
  }
  const double yaw = std::atan2(tangent.y(), tangent.x());
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
  const double speed = s_target < s ? std::max(0.0, vessel_velocity_ne_mps.dot(along)) : 0.0;
  UavTarget target;
  target.position_ned_m = Eigen::Vector3d(xy.x(), xy.y(), -config.altitude_m);
  target.velocity_ff_ned_mps = Eigen::Vector3d(speed * along.x(), speed * along.y(), 0.0);
  target.yaw_rad = std::remainder(yaw + config.yaw_offset_rad, 2.0 * M_PI);
  return target;
}

UavTarget guidance_target(const OverheadGuidanceConfig& config, const std::vector<Eigen::Vector2d>& plan_xy_m,
                          const Eigen::Vector2d& vessel_xy_m, double vessel_psi_rad, double u_mps, double v_mps) {
  const double c = std::cos(vessel_psi_rad), s = std::sin(vessel_psi_rad);
  const Eigen::Vector2d velocity_ne_mps(u_mps * c - v_mps * s, u_mps * s + v_mps * c);
  if (plan_xy_m.size() >= 2) return corridor_target(config, plan_xy_m, vessel_xy_m, velocity_ne_mps);
  return overhead_target(config, vessel_xy_m, vessel_psi_rad, velocity_ne_mps);
}

}  // namespace tandem::uav
