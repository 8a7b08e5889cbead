#include "uav_node/uav_node_config.hpp"

namespace tandem::uav {

UavNodeConfig load_uav_node_config(const std::string& path) {
  UavNodeConfig config;
  config.basics.node_name = "uav_node";
  config.basics.vehicle_id = "uav1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, config.basics);
  reader.read("usv_id", config.usv_id, core::not_empty());
  auto guidance = reader.section("guidance");
  guidance.read("period_s", config.guidance_period_s, core::in_range(0.01, 1.0));
  guidance.read("state_timeout_s", config.state_timeout_s, core::in_range(0.05, 10.0));
  guidance.read("altitude_m", config.guidance.altitude_m, core::in_range(2.0, 120.0));
  guidance.read("lead_distance_m", config.guidance.lead_distance_m, core::in_range(-50.0, 100.0));
  reader.finish();
  return config;
}

}  // namespace tandem::uav
