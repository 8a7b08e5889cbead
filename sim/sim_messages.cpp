#include "sim/sim_messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tandem::sim {

void fill_vessel_state(const core::HullState& x, const HullPlant& plant, msg::VesselState& out) {
  out.x_m(x(0));
  out.y_m(x(1));
  out.psi_rad(std::remainder(x(2), 2.0 * M_PI));
  out.u_mps(x(3));
  out.v_mps(x(4));
  out.r_radps(x(5));
  out.n_port_radps(plant.n_port_radps());
  out.n_starboard_radps(plant.n_starboard_radps());
  out.energy_j(plant.energy_j());
}

void fill_uav_state(const UavPlant& uav, msg::UavState& out) {
  const Eigen::Quaterniond q = uav.attitude();
  for (int i = 0; i < 3; ++i) {
    out.position_m()[i] = uav.position_ned_m()(i);
    out.velocity_mps()[i] = uav.velocity_ned_mps()(i);
    out.angular_rate_radps()[i] = uav.angular_rate_radps()(i);
  }
  out.q_world_body({q.w(), q.x(), q.y(), q.z()});
  out.battery_fraction(uav.battery_fraction());
  out.airborne(true);
}

void fill_mission_goal(const ScenarioGoal& goal, std::uint32_t goal_id, msg::MissionGoal& out) {
  out.goal_id(goal_id);
  out.x_m(goal.pose.x_m);
  out.y_m(goal.pose.y_m);
  out.psi_rad(goal.pose.psi_rad);
  out.heading_free(goal.heading_free);
  out.position_tolerance_m(goal.tolerance_m);
  out.cruise_speed_mps(goal.cruise_speed_mps);
}

void fill_operating_area(const Area& area, msg::MissionGoal& out) {
  out.area_m({area.x_min_m, area.x_max_m, area.y_min_m, area.y_max_m});
}

void fill_range_scan(const RangeScanData& scan, msg::RangeScan& out) {
  out.origin_x_m(scan.origin_x_m);
  out.origin_y_m(scan.origin_y_m);
  out.height_m(scan.height_m);
  out.heading_rad(scan.heading_rad);
  out.angle_min_rad(scan.angle_min_rad);
  out.angle_increment_rad(scan.angle_increment_rad);
  out.range_min_m(scan.range_min_m);
  out.range_max_m(scan.range_max_m);
  out.ranges_m(scan.ranges_m);
}

void fill_oracle_cloud(const OracleCloud& cloud, const Eigen::Vector3d& sensor_ned_m, double spacing_m,
                       msg::ObstacleCloud& out) {
  out.source(msg::OBSTACLE_SOURCE_GROUND_TRUTH);
  out.sensor_origin_m({sensor_ned_m.x(), sensor_ned_m.y(), sensor_ned_m.z()});
  out.points_xyz_m().resize(cloud.points_m.size() * 3);
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    for (int a = 0; a < 3; ++a) out.points_xyz_m()[3 * i + a] = cloud.points_m[i](a);
  }
  out.cluster_ids(cloud.cluster_ids);
  std::uint32_t clusters = 0;
  for (std::size_t i = 0; i < cloud.cluster_ids.size(); ++i) {
    if (i == 0 || cloud.cluster_ids[i] != cloud.cluster_ids[i - 1]) ++clusters;
  }
  out.cluster_count(clusters);
  out.voxel_size_m(spacing_m);
  out.observed_region_xy_m().clear();
  for (const auto& v : cloud.observed_region_m) {
    out.observed_region_xy_m().push_back(static_cast<float>(v.x()));
    out.observed_region_xy_m().push_back(static_cast<float>(v.y()));
  }
}

namespace {
void copy_pixels(const cv::Mat& image, std::vector<std::uint8_t>& out) {
  const std::size_t bytes = image.total() * image.elemSize();
  out.resize(bytes);
  if (image.isContinuous()) {
    std::memcpy(out.data(), image.data, bytes);
  } else {
    const std::size_t row = image.cols * image.elemSize();
    for (int r = 0; r < image.rows; ++r) std::memcpy(out.data() + r * row, image.ptr(r), row);
  }
}
}  // namespace

void fill_camera_frame(const RenderedFrame& frame, const CameraRendererConfig& config,
                       const Eigen::Isometry3d& T_world_camera, bool with_depth, msg::CameraFrame& out) {
  const PinholeIntrinsics& in = config.intrinsics;
  auto& k = out.intrinsics();
  k.width_px(static_cast<std::uint32_t>(in.width_px));
  k.height_px(static_cast<std::uint32_t>(in.height_px));
  k.fx_px(in.fx_px);
  k.fy_px(in.fy_px);
  k.cx_px(in.cx_px);
  k.cy_px(in.cy_px);
  k.distortion({0, 0, 0, 0, 0});
  out.encoding("rgb8");
  copy_pixels(frame.rgb, out.image());
  if (with_depth) {
    out.depth_m().resize(frame.depth_m.total());
    std::memcpy(out.depth_m().data(), frame.depth_m.ptr<float>(), frame.depth_m.total() * sizeof(float));
    // Unknown depth is NaN on the wire (+inf in the renderer: nothing in range).
    for (float& d : out.depth_m()) {
      if (!std::isfinite(d)) d = std::nanf("");
    }
  } else {
    out.depth_m().clear();
  }
  if (!frame.rgb_right.empty()) {
    copy_pixels(frame.rgb_right, out.image_right());
    out.stereo_baseline_m(config.stereo_baseline_m);
  } else {
    out.image_right().clear();
    out.stereo_baseline_m(0.0);
  }
  const Eigen::Matrix4d T = T_world_camera.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out.T_world_camera()[4 * r + c] = T(r, c);
  }
}

void fill_true_tracks(const World& world, const WorldSnapshot& snapshot, msg::ObstacleTracks& out) {
  out.tracks().clear();
  for (const Prism& prism : snapshot.prisms()) {
    const Obstacle& obstacle = world.obstacles[static_cast<std::size_t>(prism.obstacle)];
    if (!obstacle.moving() || prism.vertices_m.empty()) continue;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& v : prism.vertices_m) centre += v;
    centre /= static_cast<double>(prism.vertices_m.size());
    const Eigen::Vector2d vel = prism.velocity_mps;
    const double heading = vel.norm() > 0.0 ? std::atan2(vel.y(), vel.x()) : 0.0;
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d across(-along.y(), along.x());
    double a_min = 1e300, a_max = -1e300, c_min = 1e300, c_max = -1e300;
    for (const auto& v : prism.vertices_m) {
      a_min = std::min(a_min, (v - centre).dot(along));
      a_max = std::max(a_max, (v - centre).dot(along));
      c_min = std::min(c_min, (v - centre).dot(across));
      c_max = std::max(c_max, (v - centre).dot(across));
    }
    msg::ObstacleTrack t;
    t.track_id(static_cast<std::uint32_t>(prism.obstacle));
    t.confirmed(true);
    t.moving(vel.norm() > 0.0);
    t.x_m(centre.x());
    t.y_m(centre.y());
    t.vx_mps(vel.x());
    t.vy_mps(vel.y());
    t.heading_rad(heading);
    t.length_m(a_max - a_min);
    t.width_m(c_max - c_min);
    t.covariance().fill(0.0);
    t.existence(1.0);
    t.sources(msg::TRACK_SOURCE_GROUND_TRUTH);
    t.name(obstacle.name.substr(0, 64));
    out.tracks().push_back(t);
  }
}

}  // namespace tandem::sim
