#include "shared/core/pinhole.hpp"

#include <algorithm>

namespace tandem::core {

PinholeIntrinsics scaled(const PinholeIntrinsics& k, int width_px, int height_px) {
  const double sx = static_cast<double>(width_px) / k.width_px;
  const double sy = static_cast<double>(height_px) / k.height_px;
  PinholeIntrinsics out;
  out.width_px = width_px;
  out.height_px = height_px;
  out.fx_px = k.fx_px * sx;
  out.fy_px = k.fy_px * sy;
  out.cx_px = (k.cx_px + 0.5) * sx - 0.5;
  out.cy_px = (k.cy_px + 0.5) * sy - 0.5;
  return out;
}

Eigen::Vector3d camera_ray(const PinholeIntrinsics& k, double u_px, double v_px) {
  return Eigen::Vector3d((u_px - k.cx_px) / k.fx_px, (v_px - k.cy_px) / k.fy_px, 1.0).normalized();
}

Eigen::Vector3d pixel_ray_world(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera, double u_px,
                                double v_px) {
  return T_world_camera.linear() * camera_ray(k, u_px, v_px);
}

std::optional<Eigen::Vector2d> project_to_pixel(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                                const Eigen::Vector3d& p_world_m) {
  const Eigen::Vector3d c = T_world_camera.inverse() * p_world_m;
  if (!(c.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(k.fx_px * c.x() / c.z() + k.cx_px, k.fy_px * c.y() / c.z() + k.cy_px);
}

Eigen::Vector3d back_project(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera, double u_px,
                             double v_px, double depth_m) {
  const Eigen::Vector3d c((u_px - k.cx_px) / k.fx_px * depth_m, (v_px - k.cy_px) / k.fy_px * depth_m, depth_m);
  return T_world_camera * c;
}

std::optional<Eigen::Vector3d> water_plane_point(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                                 double u_px, double v_px, double max_range_m) {
  const Eigen::Vector3d dir = pixel_ray_world(k, T_world_camera, u_px, v_px);
  const Eigen::Vector3d origin = T_world_camera.translation();
  if (!(dir.z() > 1e-9) || !(origin.z() < 0.0)) return std::nullopt;
  const double t = -origin.z() / dir.z();
  if (t > max_range_m) return std::nullopt;
  Eigen::Vector3d p = origin + t * dir;
  p.z() = 0.0;  // exactly on the plane
  return p;
}

std::vector<Eigen::Vector2d> camera_footprint(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                              double max_range_m) {
  const double corners[4][2] = {
      {0.0, 0.0}, {k.width_px - 1.0, 0.0}, {k.width_px - 1.0, k.height_px - 1.0}, {0.0, k.height_px - 1.0}};
  std::vector<Eigen::Vector2d> polygon;
  const Eigen::Vector3d origin = T_world_camera.translation();
  for (const auto& c : corners) {
    const Eigen::Vector3d dir = pixel_ray_world(k, T_world_camera, c[0], c[1]);
    // Water at z = 0 (NED, the camera above it has z < 0).
    double t = max_range_m;
    if (dir.z() > 1e-9) t = std::min(t, -origin.z() / dir.z());
    polygon.push_back((origin + t * dir).head<2>());
  }
  return polygon;
}

}  // namespace tandem::core
