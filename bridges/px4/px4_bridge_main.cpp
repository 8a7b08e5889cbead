// px4_bridge: Tandem's UAV topics <-> PX4's DDS topics (px4_bridge.hpp).
// This file is only the command line.
#include <string>

#include "bridges/px4/px4_bridge.hpp"
#include "bridges/px4/px4_bridge_config.hpp"
#include "shared/dds/node_runtime.hpp"

int main(int argc, char** argv) {
  using tandem::bridge::Px4BridgeConfig;
  return tandem::dds::node_main<Px4BridgeConfig>(
      argc, argv,
      {"px4_bridge", "px4_bridge: Tandem's UAV topics <-> PX4's DDS topics (uXRCE-DDS)", "config/px4_bridge.yaml"}, {},
      [](const std::string& config_path) { return tandem::bridge::load_px4_bridge_config(config_path); },
      [](const Px4BridgeConfig& config, const tandem::dds::CommandLine& cli) {
        tandem::bridge::Px4Bridge bridge(config);
        return bridge.run(cli.run_for_s);
      });
}
