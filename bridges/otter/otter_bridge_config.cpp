#include "bridges/otter/otter_bridge_config.hpp"

namespace tandem::bridge {

OtterBridgeConfig load_otter_bridge_config(const std::string& path) {
  OtterBridgeConfig c;
  c.basics.node_name = "otter_bridge";
  c.basics.vehicle_id = "usv1";
  auto reader = core::ConfigReader::from_file(path);
  dds::read_node_basics(reader, c.basics);
  auto link = reader.section("link");
  read_otter_link_config(link, c.link);
  reader.read("max_state_age_s", c.max_state_age_s, core::in_range(0.01, 60.0));
  reader.read("loop_period_s", c.loop_period_s, core::in_range(0.001, 0.1));
  reader.read("max_command_future_s", c.max_command_future_s, core::in_range(0.0, 60.0));
  reader.finish();
  return c;
}

}  // namespace tandem::bridge
