#include "sim/sim_node_config.hpp"

namespace tandem::sim {

SimNodeConfig load_sim_node_config(const std::string& path) {
  SimNodeConfig config;
  config.basics.node_name = "sim_node";
  config.basics.vehicle_id = "usv1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, config.basics);

  auto vessel = reader.section("vessel");
  vessel.require("params_file", config.vessel_params_file, core::not_empty());
  config.vessel_params_file = vessel.resolve_path(config.vessel_params_file);
  config.vessel = core::load_otter_params(config.vessel_params_file);
  auto initial = vessel.section("initial");
  initial.read("x_m", config.hull.initial_state[0]);
  initial.read("y_m", config.hull.initial_state[1]);
  initial.read("psi_rad", config.hull.initial_state[2]);
  initial.read("u_mps", config.hull.initial_state[3]);

  auto simulation = reader.section("simulation");
  simulation.read("internal_step_s", config.hull.internal_step_s, core::in_range(1e-4, 0.01));
  simulation.read("publish_period_s", config.publish_period_s, core::in_range(0.001, 1.0));
  simulation.read("real_time_factor", config.real_time_factor, core::in_range(0.01, 100.0));
  if (config.publish_period_s < config.hull.internal_step_s) {
    simulation.fail("publish_period_s", "a period no shorter than simulation.internal_step_s");
  }

  reader.read("uav_id", config.uav_id, core::not_empty());
  auto goal = reader.section("goal");
  goal.read("publish", config.publish_goal);
  goal.read("x_m", config.goal.x_m);
  goal.read("y_m", config.goal.y_m);
  goal.read("psi_rad", config.goal.psi_rad);
  goal.read("heading_free", config.goal.heading_free);
  goal.read("tolerance_m", config.goal.tolerance_m, core::positive<double>());
  goal.read("cruise_speed_mps", config.goal.cruise_speed_mps, core::in_range(0.0, 3.0));
  reader.finish();
  return config;
}

}  // namespace tandem::sim
