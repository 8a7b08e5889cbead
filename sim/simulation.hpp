// The whole simulated world in one object, free of any middleware: the
// scenario's obstacles (boats moving), the Otter, the UAV, the UAV's camera,
// the USV's range sensor and a navigation-sensor model, all on one
// simulation clock. sim_node wraps it in DDS; tests and the experiment runner
// drive it directly, as fast as the CPU allows.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <random>

#include "shared/core/otter_model.hpp"
#include "sim/camera_renderer.hpp"
#include "sim/hull_plant.hpp"
#include "sim/range_sensor.hpp"
#include "sim/scenario.hpp"
#include "sim/uav_plant.hpp"

namespace tandem::sim {

// What a GNSS receiver and an IMU make of the true state: white noise on
// position, heading and velocities (an RTK-grade receiver by default).
struct NavigationNoise {
  double position_stddev_m = 0.02;
  double heading_stddev_rad = 0.005;
  double velocity_stddev_mps = 0.02;
  double yaw_rate_stddev_radps = 0.002;
};

struct CameraMount {
  CameraRendererConfig renderer;
  Eigen::Vector3d offset_body_m = Eigen::Vector3d(0.0, 0.0, 0.1);  // below the UAV's centre
};

// Until it gets a setpoint of its own, the simulated UAV flies over the USV
// like this (what uav_node's guidance also does by default).
struct UavFollowDefault {
  double altitude_m = 30.0;
  double lead_distance_m = 10.0;  // ahead of the USV along its heading
};

struct SimulationConfig {
  HullPlantConfig hull;
  UavPlantConfig uav;
  CameraMount camera;
  RangeSensorConfig range_sensor;
  NavigationNoise navigation;
  double uav_start_altitude_m = 30.0;  // the UAV starts above the USV's start
  UavFollowDefault uav_follow;
};

class Simulation {
 public:
  // The model must outlive the simulation.
  Simulation(const Scenario& scenario, const core::OtterModel& model, const SimulationConfig& config);

  void command_thrust(const core::HullControl& tau, double valid_for_s);
  void command_uav(const UavSetpointCommand& setpoint);
  // Advances every plant by `duration_s` of simulated time.
  void advance(double duration_s);

  double time_s() const { return hull_.time_s(); }
  const Scenario& scenario() const { return scenario_; }
  const HullPlant& hull() const { return hull_; }
  const UavPlant& uav() const { return uav_; }
  WorldSnapshot snapshot() const { return scenario_.world.at(time_s()); }

  // The true state, and what the vessel's navigation sensors report (noisy,
  // deterministic in the scenario's seed and the call order).
  const core::HullState& true_state() const { return hull_.state(); }
  core::HullState estimated_state();

  RangeScanData scan();
  Eigen::Isometry3d T_world_camera() const;
  // Renders the camera at the current time (frame_index seeds its noise).
  RenderedFrame render_camera(std::uint64_t frame_index) const;
  const CameraRendererConfig& camera_config() const { return config_.camera.renderer; }
  // For rendering off the simulation thread (render() is const and thread-safe).
  const CameraRenderer& renderer() const { return renderer_; }

  // Distance from the hull's centre to the nearest obstacle now, and whether
  // the hull (a disc of `radius_m`) touches one.
  double clearance_m() const;
  bool collided(double hull_radius_m) const { return clearance_m() < hull_radius_m; }

 private:
  Scenario scenario_;
  SimulationConfig config_;
  HullPlant hull_;
  UavPlant uav_;
  RangeSensor range_sensor_;
  CameraRenderer renderer_;
  Eigen::Isometry3d T_uav_camera_;
  bool uav_commanded_ = false;
  std::mt19937_64 navigation_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// The hull state at a scenario's start (at rest).
core::HullState start_state(const Scenario& scenario);

}  // namespace tandem::sim
