#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::sim {

namespace {
// Independent random streams from one scenario seed.
constexpr std::uint64_t kHullStream = 1, kUavStream = 2, kRangeStream = 3, kNavStream = 4, kCameraStream = 5;
std::uint64_t stream(std::uint64_t seed, std::uint64_t which) { return seed * 0x9e3779b97f4a7c15ull + which; }

HullPlantConfig at_start(HullPlantConfig config, const Scenario& s) {
  config.initial_state = start_state(s);
  return config;
}

UavPlantConfig above_start(UavPlantConfig config, const Scenario& s, double altitude_m) {
  config.initial_position_ned_m = Eigen::Vector3d(s.start.x_m, s.start.y_m, -altitude_m);
  config.initial_yaw_rad = s.start.psi_rad;
  return config;
}
}  // namespace

core::HullState start_state(const Scenario& scenario) {
  core::HullState x = core::HullState::Zero();
  x << scenario.start.x_m, scenario.start.y_m, scenario.start.psi_rad, 0.0, 0.0, 0.0;
  return x;
}

Simulation::Simulation(const Scenario& scenario, const core::OtterModel& model, const SimulationConfig& config)
    : scenario_(scenario),
      config_(config),
      hull_(model, at_start(config.hull, scenario), scenario.disturbances, stream(scenario.seed, kHullStream)),
      uav_(above_start(config.uav, scenario, config.uav_start_altitude_m), stream(scenario.seed, kUavStream)),
      range_sensor_(config.range_sensor, stream(scenario.seed, kRangeStream)),
      renderer_(config.camera.renderer, stream(scenario.seed, kCameraStream)),
      T_uav_camera_(downward_camera_mount(config.camera.offset_body_m)),
      navigation_rng_(stream(scenario.seed, kNavStream)) {}

void Simulation::command_thrust(const core::HullControl& tau, double valid_for_s) {
  hull_.command(tau, hull_.time_s() + valid_for_s);
}

void Simulation::command_uav(const UavSetpointCommand& setpoint) {
  uav_commanded_ = true;
  uav_.set_setpoint(setpoint);
}

void Simulation::advance(double duration_s) {
  // In slices, so the default UAV follow setpoint tracks the moving USV
  // (an autopilot gets its setpoints at about this rate).
  constexpr double kSliceS = 0.05;
  while (duration_s > 1e-12) {
    const double slice = std::min(kSliceS, duration_s);
    if (!uav_commanded_) {
      const core::HullState& x = hull_.state();
      const double c = std::cos(x(2)), s = std::sin(x(2));
      UavSetpointCommand follow;
      follow.position_ned_m =
          Eigen::Vector3d(x(0) + config_.uav_follow.lead_distance_m * c, x(1) + config_.uav_follow.lead_distance_m * s,
                          -config_.uav_follow.altitude_m);
      follow.velocity_ff_ned_mps = Eigen::Vector3d(x(3) * c - x(4) * s, x(3) * s + x(4) * c, 0.0);
      follow.yaw_rad = x(2);
      uav_.set_setpoint(follow);
    }
    hull_.advance(slice);
    uav_.advance(slice);
    duration_s -= slice;
  }
}

core::HullState Simulation::estimated_state() {
  const NavigationNoise& n = config_.navigation;
  core::HullState x = hull_.state();
  x(0) += n.position_stddev_m * normal_(navigation_rng_);
  x(1) += n.position_stddev_m * normal_(navigation_rng_);
  x(2) += n.heading_stddev_rad * normal_(navigation_rng_);
  x(3) += n.velocity_stddev_mps * normal_(navigation_rng_);
  x(4) += n.velocity_stddev_mps * normal_(navigation_rng_);
  x(5) += n.yaw_rate_stddev_radps * normal_(navigation_rng_);
  return x;
}

RangeScanData Simulation::scan() { return range_sensor_.scan(snapshot(), hull_.state()); }

Eigen::Isometry3d Simulation::T_world_camera() const { return uav_.T_world_body() * T_uav_camera_; }

RenderedFrame Simulation::render_camera(std::uint64_t frame_index) const {
  return renderer_.render(scenario_.world, snapshot(), T_world_camera(), time_s(), frame_index);
}

double Simulation::clearance_m() const { return snapshot().distance_to_obstacles(hull_.state().head<2>()); }

}  // namespace tandem::sim
