#include "tests/dds/probe_messages.hpp"

#include <cmath>

namespace tandem::testing {

namespace {
constexpr int kPlanPoints = 600;

float coordinate(int i, int axis, unsigned seed) {
  // Irregular but exactly reproducible values (float arithmetic on small ints).
  return static_cast<float>((i * 37 + axis * 101 + static_cast<int>(seed) * 7) % 20011) * 0.01f - 100.0f;
}
}  // namespace

msg::ObstacleCloud make_cloud(int points, unsigned seed) {
  msg::ObstacleCloud cloud;
  cloud.header().frame_id("world");
  cloud.header().vehicle_id("uav1");
  cloud.source(msg::OBSTACLE_SOURCE_UAV_CAMERA);
  cloud.points_xyz_m().resize(static_cast<std::size_t>(points) * 3);
  cloud.cluster_ids().resize(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    for (int a = 0; a < 3; ++a) cloud.points_xyz_m()[3 * i + a] = coordinate(i, a, seed);
    cloud.cluster_ids()[i] = static_cast<std::uint32_t>(i / 100);
  }
  cloud.cluster_count(static_cast<std::uint32_t>((points + 99) / 100));
  cloud.voxel_size_m(0.25);
  cloud.sensor_origin_m({1.0, 2.0, -30.0});
  return cloud;
}

std::string check_cloud(const msg::ObstacleCloud& cloud, int points, unsigned seed) {
  const msg::ObstacleCloud expected = make_cloud(points, seed);
  if (cloud.points_xyz_m().size() != expected.points_xyz_m().size()) {
    return "has " + std::to_string(cloud.points_xyz_m().size() / 3) + " points, expected " + std::to_string(points);
  }
  if (cloud.points_xyz_m() != expected.points_xyz_m()) return "point coordinates differ";
  if (cloud.cluster_ids() != expected.cluster_ids()) return "cluster ids differ";
  if (cloud.cluster_count() != expected.cluster_count() || cloud.sensor_origin_m() != expected.sensor_origin_m() ||
      cloud.source() != expected.source() || cloud.voxel_size_m() != expected.voxel_size_m() ||
      cloud.header().vehicle_id() != expected.header().vehicle_id()) {
    return "metadata differs";
  }
  return "";
}

msg::Trajectory make_plan(unsigned plan_id) {
  msg::Trajectory plan;
  plan.header().frame_id("world");
  plan.header().vehicle_id("usv1");
  plan.plan_id(plan_id);
  plan.goal_id(3);
  plan.kind(msg::TRAJECTORY_KIND_OPTIMISED);
  plan.solver_status("optimised");
  plan.clearance_min_m(1.5);
  for (int i = 0; i < kPlanPoints; ++i) {
    msg::TrajectoryPoint p;
    const double t = 0.05 * i;
    p.t_s(t);
    p.x_m(1.6 * t);
    p.y_m(std::sin(0.1 * t));
    p.psi_rad(0.01 * i);
    p.u_mps(1.6);
    p.tau_u_n(124.0 + i % 7);
    p.tau_r_nm(-3.0 + i % 5);
    plan.points().push_back(p);
  }
  return plan;
}

std::string check_plan(const msg::Trajectory& plan, unsigned plan_id) {
  const msg::Trajectory expected = make_plan(plan_id);
  if (plan.plan_id() != plan_id) return "plan id " + std::to_string(plan.plan_id());
  if (plan.points().size() != expected.points().size()) return "wrong number of points";
  if (!(plan.points() == expected.points())) return "points differ";
  if (plan.kind() != expected.kind() || plan.solver_status() != expected.solver_status()) {
    return "metadata differs";
  }
  return "";
}

}  // namespace tandem::testing
