#include "sim/sim_node_config.hpp"

namespace tandem::sim {

namespace {

void read_camera(core::ConfigReader& r, CameraMount& camera) {
  auto& in = camera.renderer.intrinsics;
  r.read("width_px", in.width_px, core::in_range(16, 4096));
  r.read("height_px", in.height_px, core::in_range(16, 4096));
  r.read("fx_px", in.fx_px, core::positive<double>());
  r.read("fy_px", in.fy_px, core::positive<double>());
  in.cx_px = 0.5 * (in.width_px - 1);
  in.cy_px = 0.5 * (in.height_px - 1);
  r.read("cx_px", in.cx_px);
  r.read("cy_px", in.cy_px);
  r.read("stereo_baseline_m", camera.renderer.stereo_baseline_m, core::in_range(0.0, 5.0));
  r.read("noise_stddev", camera.renderer.appearance.noise_stddev, core::in_range(0.0, 50.0));
  r.read("max_range_m", camera.renderer.max_range_m, core::positive<double>());
}

void read_uav(core::ConfigReader& r, SimulationConfig& s) {
  UavPlantConfig& u = s.uav;
  r.read("start_altitude_m", s.uav_start_altitude_m, core::in_range(1.0, 500.0));
  r.read("follow_altitude_m", s.uav_follow.altitude_m, core::in_range(1.0, 500.0));
  r.read("follow_lead_distance_m", s.uav_follow.lead_distance_m, core::in_range(-100.0, 100.0));
  r.read("max_horizontal_speed_mps", u.max_horizontal_speed_mps, core::in_range(0.1, 40.0));
  r.read("max_vertical_speed_mps", u.max_vertical_speed_mps, core::in_range(0.1, 20.0));
  r.read("max_acceleration_mps2", u.max_acceleration_mps2, core::in_range(0.1, 20.0));
  r.read("max_yaw_rate_radps", u.max_yaw_rate_radps, core::in_range(0.01, 10.0));
  r.read("sway_stddev_rad", u.sway_stddev_rad, core::in_range(0.0, 0.5));
  r.read("sway_time_constant_s", u.sway_time_constant_s, core::positive<double>());
  r.read("battery_endurance_s", u.battery_endurance_s, core::positive<double>());
}

void read_range_sensor(core::ConfigReader& r, RangeSensorConfig& c) {
  r.read("height_m", c.height_m, core::in_range(0.1, 10.0));
  r.read("range_min_m", c.range_min_m, core::in_range(0.0, 10.0));
  r.read("range_max_m", c.range_max_m, core::in_range(1.0, 500.0));
  double fov_deg = c.field_of_view_rad * 180.0 / M_PI;
  r.read("field_of_view_deg", fov_deg, core::in_range(1.0, 360.0));
  c.field_of_view_rad = fov_deg * M_PI / 180.0;
  r.read("beams", c.beams, core::in_range(2, 10000));
  r.read("range_noise_stddev_m", c.range_noise_stddev_m, core::in_range(0.0, 5.0));
}

void read_navigation(core::ConfigReader& r, NavigationNoise& n) {
  r.read("position_stddev_m", n.position_stddev_m, core::in_range(0.0, 20.0));
  r.read("heading_stddev_rad", n.heading_stddev_rad, core::in_range(0.0, 1.0));
  r.read("velocity_stddev_mps", n.velocity_stddev_mps, core::in_range(0.0, 5.0));
  r.read("yaw_rate_stddev_radps", n.yaw_rate_stddev_radps, core::in_range(0.0, 1.0));
}

void read_emulator(core::ConfigReader& r, SimNodeConfig& c) {
  r.read("enabled", c.otter_emulator_enabled);
  int port = c.otter_emulator.port;
  r.read("port", port, core::in_range(0, 65535));
  c.otter_emulator.port = static_cast<std::uint16_t>(port);
  r.read("telemetry_rate_hz", c.otter_emulator.telemetry_rate_hz, core::in_range(0.1, 100.0));
  r.read("origin_lat_deg", c.otter_emulator.origin_lat_deg, core::in_range(-89.0, 89.0));
  r.read("origin_lon_deg", c.otter_emulator.origin_lon_deg, core::in_range(-180.0, 180.0));
  r.read("command_timeout_s", c.otter_emulator.command_timeout_s, core::in_range(0.05, 60.0));
}

void read_px4_emulator(core::ConfigReader& r, SimNodeConfig& c) {
  r.read("enabled", c.px4_emulator_enabled);
  Px4EmulatorConfig& p = c.px4_emulator;
  r.read("px4_namespace", p.px4_namespace);
  std::vector<double> origin{p.local_origin_in_world_m(0), p.local_origin_in_world_m(1), p.local_origin_in_world_m(2)};
  r.read("local_origin_in_world_m", origin, core::has_size(3, "north, east, down"));
  p.local_origin_in_world_m = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  r.read("boot_time_s", p.boot_time_s, core::in_range(0.0, 1e6));
  r.read("offboard_loss_timeout_s", p.offboard_loss_timeout_s, core::in_range(0.1, 60.0));
  r.read("status_period_s", p.status_period_s, core::in_range(0.01, 10.0));
}

}  // namespace

SimNodeConfig load_sim_node_config(const std::string& path, const std::string& scenario_override) {
  SimNodeConfig config;
  config.basics.node_name = "sim_node";
  config.basics.vehicle_id = "usv1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, config.basics);
  reader.read("uav_id", config.uav_id, core::not_empty());

  reader.require("scenario", config.scenario_file, core::not_empty());
  config.scenario_file = scenario_override.empty() ? reader.resolve_path(config.scenario_file) : scenario_override;
  config.scenario = load_scenario(config.scenario_file);

  auto vessel = reader.section("vessel");
  vessel.require("params_file", config.vessel_params_file, core::not_empty());
  config.vessel_params_file = vessel.resolve_path(config.vessel_params_file);
  config.vessel = core::load_otter_params(config.vessel_params_file);

  auto sim = reader.section("simulation");
  std::string mode = "realtime";
  sim.read("mode", mode, core::one_of({"realtime", "lockstep"}));
  config.mode = mode == "lockstep" ? SimMode::kLockstep : SimMode::kRealTime;
  sim.read("real_time_factor", config.real_time_factor, core::in_range(0.01, 100.0));
  sim.read("internal_step_s", config.simulation.hull.internal_step_s, core::in_range(1e-4, 0.01));
  config.simulation.uav.internal_step_s = config.simulation.hull.internal_step_s;
  sim.read("state_period_s", config.state_period_s, core::in_range(0.005, 1.0));
  sim.read("camera_period_s", config.camera_period_s, core::in_range(0.0, 10.0));
  sim.read("scan_period_s", config.scan_period_s, core::in_range(0.0, 10.0));
  sim.read("command_watchdog_s", config.command_watchdog_s, core::in_range(0.05, 10.0));
  sim.read("lockstep_period_s", config.lockstep_period_s, core::in_range(0.01, 1.0));
  sim.read("lockstep_timeout_s", config.lockstep_timeout_s, core::in_range(0.01, 60.0));
  sim.read("lockstep_wait_for_usv_s", config.lockstep_wait_for_usv_s, core::in_range(0.0, 600.0));
  sim.read("duration_s", config.duration_s, core::in_range(0.0, 1e6));
  if (config.state_period_s < config.simulation.hull.internal_step_s) {
    sim.fail("state_period_s", "a period no shorter than simulation.internal_step_s");
  }

  auto camera = reader.section("camera");
  read_camera(camera, config.simulation.camera);
  auto uav = reader.section("uav");
  read_uav(uav, config.simulation);
  auto scan = reader.section("range_sensor");
  read_range_sensor(scan, config.simulation.range_sensor);
  auto nav = reader.section("navigation_noise");
  read_navigation(nav, config.simulation.navigation);
  auto propulsion = reader.section("propulsion");
  auto& p = config.simulation.hull.propulsion;
  propulsion.read("propeller_diameter_m", p.propeller_diameter_m, core::in_range(0.01, 2.0));
  propulsion.read("drive_efficiency", p.drive_efficiency, core::in_range(0.01, 1.0));
  auto px4 = reader.section("px4_emulator");
  read_px4_emulator(px4, config);
  if (config.px4_emulator_enabled && config.mode == SimMode::kLockstep) {
    px4.fail("enabled", "false in lockstep mode (PX4's clock, like the real one, runs in real time)");
  }
  auto emulator = reader.section("otter_emulator");
  read_emulator(emulator, config);

  reader.read("publish_goal", config.publish_goal);
  auto truth = reader.section("ground_truth_obstacles");
  truth.read("enabled", config.ground_truth_obstacles);
  truth.read("period_s", config.ground_truth_period_s, core::in_range(0.01, 60.0));
  truth.read("spacing_m", config.ground_truth_spacing_m, core::in_range(0.05, 5.0));
  reader.finish();
  return config;
}

}  // namespace tandem::sim
