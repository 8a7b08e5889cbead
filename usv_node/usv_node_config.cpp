#include "usv_node/usv_node_config.hpp"

#include "usv_node/planning/planner_config.hpp"

namespace tandem::usv {

UsvNodeConfig load_usv_node_config(const std::string& path) {
  UsvNodeConfig config;
  config.basics.node_name = "usv_node";
  config.basics.vehicle_id = "usv1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, config.basics);

  auto vessel = reader.section("vessel");
  vessel.require("params_file", config.vessel_params_file, core::not_empty());
  config.vessel_params_file = vessel.resolve_path(config.vessel_params_file);
  config.vessel = core::load_otter_params(config.vessel_params_file);

  reader.read("progress_log_period_s", config.progress_log_period_s, core::in_range(0.0, 3600.0));
  auto control = reader.section("control");
  control.read("period_s", config.control_period_s, core::in_range(0.01, 1.0));
  control.read("command_valid_for_s", config.command_valid_for_s, core::in_range(0.01, 10.0));
  control.read("state_timeout_s", config.state_timeout_s, core::in_range(0.05, 10.0));
  auto& mission = config.mission;
  mission.max_prediction_s = config.state_timeout_s;
  control.read("replan_lead_s", mission.replan_lead_s, core::in_range(0.0, 10.0));
  control.read("replan_tracking_error_m", mission.replan_tracking_error_m, core::in_range(0.1, 100.0));
  control.read("wait_for_map_s", mission.wait_for_map_s, core::in_range(0.0, 600.0));
  control.read("speed_without_uav_mps", mission.speed_without_uav_mps, core::in_range(0.0, 3.0));
  control.read("uav_node_name", config.uav_node_name);
  control.read("default_cruise_speed_mps", mission.default_cruise_speed_mps, core::in_range(0.1, 3.0));
  if (config.command_valid_for_s <= config.control_period_s) {
    control.fail("command_valid_for_s", "a time longer than control.period_s");
  }
  auto seek = control.section("goal_seeking");
  auto& g = mission.goal_seeking;
  seek.read("heading_gain_nm_per_rad", g.heading_gain_nm_per_rad, core::positive<double>());
  seek.read("yaw_rate_damping_nms", g.yaw_rate_damping_nms, core::non_negative<double>());
  seek.read("speed_gain_ns_per_m", g.speed_gain_ns_per_m, core::non_negative<double>());
  seek.read("slowdown_distance_m", g.slowdown_distance_m, core::positive<double>());
  seek.read("max_heading_error_for_speed_rad", g.max_heading_error_for_speed_rad, core::in_range(0.1, 3.2));
  std::string tracker = to_string(mission.tracker);
  control.read("tracker", tracker, core::one_of({"nmpc", "pid", "path_follower"}));
  mission.tracker = tracker_from_string(tracker);
  // One control period: the trackers are stepped at it (the NMPC's move
  // blocking and the PID's integrators assume it).
  mission.nmpc.control_period_s = config.control_period_s;
  mission.pid.control_period_s = config.control_period_s;
  auto nmpc = control.section("nmpc");
  read_nmpc_config(nmpc, mission.nmpc);
  auto current = control.section("current_estimator");
  read_current_estimator_config(current, mission.current_estimator);
  auto pid = control.section("pid");
  read_pid_config(pid, mission.pid);
  auto follow = control.section("path_following");
  follow.read("lookahead_m", mission.path_following.lookahead_m, core::in_range(0.5, 50.0));
  follow.read("search_window_m", mission.path_following.search_window_m, core::in_range(1.0, 200.0));

  auto map = reader.section("map");
  auto& area = config.planning.area;
  map.require("x_min_m", area.x_min_m);
  map.require("x_max_m", area.x_max_m);
  map.require("y_min_m", area.y_min_m);
  map.require("y_max_m", area.y_max_m);
  if (area.x_max_m <= area.x_min_m) map.fail("x_max_m", "a value above x_min_m");
  if (area.y_max_m <= area.y_min_m) map.fail("y_max_m", "a value above y_min_m");
  auto& m = config.planning.map;
  map.read("resolution_m", m.resolution_m, core::in_range(0.05, 5.0));
  map.read("margin_m", m.margin_m, core::in_range(0.0, 100.0));
  map.read("geofence", m.geofence);
  map.read("max_memory_mib", config.max_map_mib, core::in_range(1.0, 1e6));
  map.read("max_distance_m", m.max_distance_m, core::in_range(1.0, 500.0));
  map.read("min_point_height_m", m.min_point_height_m, core::in_range(0.0, 10.0));

  auto moving = reader.section("moving_obstacles");
  auto& mo = config.planning.moving;
  moving.read("enabled", mo.enabled);
  moving.read("keep_apart", mo.keep_apart);
  moving.read("keep_out_lead_s", mo.keep_out_lead_s, core::in_range(0.0, 60.0));
  moving.read("scan_lead_s", mo.scan_lead_s, core::in_range(0.0, 60.0));
  moving.read("forget_history_s", mo.forget_history_s, core::in_range(0.0, 120.0));
  moving.read("predict", mo.predict);
  moving.read("min_extent_m", mo.min_extent_m, core::in_range(0.0, 100.0));
  moving.read("track_scans", mo.track_scans);
  moving.read("moving_on_speed_mps", mo.tracker.moving_on_speed_mps, core::in_range(0.05, 20.0));
  moving.read("moving_off_speed_mps", mo.tracker.moving_off_speed_mps, core::in_range(0.0, 20.0));
  if (mo.tracker.moving_off_speed_mps > mo.tracker.moving_on_speed_mps) {
    moving.fail("moving_off_speed_mps", "a value at most moving_on_speed_mps");
  }
  moving.read("max_target_speed_mps", mo.tracker.max_speed_mps, core::in_range(0.5, 100.0));
  moving.read("confirm_hits", mo.tracker.confirm_hits, core::in_range(1, 100));
  moving.read("confirm_window", mo.tracker.confirm_window, core::in_range(1, 100));
  if (mo.tracker.confirm_hits > mo.tracker.confirm_window) moving.fail("confirm_hits", "at most confirm_window");

  auto inputs = reader.section("inputs");
  InputLimits& in = config.inputs;
  int max_points = static_cast<int>(in.max_cloud_points);
  inputs.read("max_cloud_points", max_points, core::in_range(1, 100'000'000));
  in.max_cloud_points = static_cast<std::size_t>(max_points);
  inputs.read("max_cloud_age_s", in.max_cloud_age_s, core::in_range(0.01, 3600.0));
  inputs.read("max_future_s", in.max_future_s, core::in_range(0.0, 60.0));
  inputs.read("area_margin_m", in.area_margin_m, core::in_range(0.0, 10000.0));

  auto goals = reader.section("goals");
  goals.read("max_future_s", config.goals.max_future_s, core::in_range(0.0, 3600.0));
  goals.read("max_age_s", config.goals.max_age_s, core::in_range(0.0, 1e7));
  goals.read("settle_s", config.goal_settle_s, core::in_range(0.0, 10.0));

  reader.read("state_file", config.state_file);
  if (!config.state_file.empty()) config.state_file = reader.resolve_path(config.state_file);

  auto planning = reader.section("planning");
  read_planner_config(planning, config.planning.planner);
  auto optimisation = reader.section("optimisation");
  optimisation.read("enabled", config.planning.optimise);
  read_optimiser_config(optimisation, config.planning.optimiser);
  reader.finish();
  return config;
}

}  // namespace tandem::usv
