// The pinhole camera both the simulator's renderer and the UAV's perception
// use: the paper's u = fx x / z + cx, v = fy y / z + cy in the camera frame
// (x right, y down, z along the optical axis), and its inverse, a pixel's
// ray. Pixel (u, v) (column, row) has its centre at image coordinates (u, v),
// OpenCV's convention. The world is NED; T_world_camera is the camera's pose
// in it (T_world_camera = T_world_uav * T_uav_camera).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace tandem::core {

struct PinholeIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 500.0;
  double fy_px = 500.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
};

// The same camera's intrinsics for the image resized to width x height
// (pixel centres map onto pixel centres).
PinholeIntrinsics scaled(const PinholeIntrinsics& k, int width_px, int height_px);

// Unit direction, in the camera frame, of the ray through image point (u, v).
Eigen::Vector3d camera_ray(const PinholeIntrinsics& k, double u_px, double v_px);

// Unit direction, in the world, of the ray through image point (u_px, v_px);
// the ray starts at T_world_camera.translation().
Eigen::Vector3d pixel_ray_world(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera, double u_px,
                                double v_px);

// The image point (u, v) a world point projects to; nullopt when the point is
// not in front of the camera (its camera z <= 0). Not clipped to the image.
std::optional<Eigen::Vector2d> project_to_pixel(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                                const Eigen::Vector3d& p_world_m);

// The world point of pixel (u, v) at `depth_m` along the optical axis (the
// paper's T_world_camera * (s K^-1 [u v 1]^T)).
Eigen::Vector3d back_project(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera, double u_px,
                             double v_px, double depth_m);

// Where the ray of pixel (u, v) meets the water plane z = 0 (NED, the camera
// above it); nullopt when the ray does not go down to it within max_range_m.
std::optional<Eigen::Vector3d> water_plane_point(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                                 double u_px, double v_px, double max_range_m);

// The polygon where the camera's view meets the water (the four image
// corners' rays; a ray above the horizon is cut at `max_range_m`).
std::vector<Eigen::Vector2d> camera_footprint(const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                              double max_range_m);

}  // namespace tandem::core
