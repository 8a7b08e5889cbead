#include "usv_node/usv_node_config.hpp"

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
  control.read("default_cruise_speed_mps", config.default_cruise_speed_mps,
               core::in_range(0.1, 3.0));
  if (config.command_valid_for_s <= config.control_period_s) {
    control.fail("command_valid_for_s", "a time longer than control.period_s");
  }
  auto seek = control.section("goal_seeking");
  auto& g = config.goal_seeking;
  seek.read("heading_gain_nm_per_rad", g.heading_gain_nm_per_rad, core::positive<double>());
  seek.read("yaw_rate_damping_nms", g.yaw_rate_damping_nms, core::non_negative<double>());
  seek.read("speed_gain_ns_per_m", g.speed_gain_ns_per_m, core::non_negative<double>());
  seek.read("slowdown_distance_m", g.slowdown_distance_m, core::positive<double>());
  seek.read("max_heading_error_for_speed_rad", g.max_heading_error_for_speed_rad,
            core::in_range(0.1, 3.2));
  reader.finish();
  return config;
}

}  // namespace tandem::usv
