// otter_bridge: Tandem's vessel topics <-> the Otter's on-board system over
// TCP (otter_bridge.hpp). This file is only the command line.
#include <cstdint>
#include <string>

#include "bridges/otter/otter_bridge.hpp"
#include "bridges/otter/otter_bridge_config.hpp"
#include "shared/dds/node_runtime.hpp"

int main(int argc, char** argv) {
  using tandem::bridge::OtterBridgeConfig;
  int port = -1;  // --port; -1: the config's
  return tandem::dds::node_main<OtterBridgeConfig>(
      argc, argv,
      {"otter_bridge", "otter_bridge: Tandem's vessel topics <-> the Otter's on-board system over TCP",
       "config/otter_bridge.yaml"},
      [&](CLI::App& app) {
        app.add_option("--port", port, "the OBS's TCP port (default: the config's)")->check(CLI::Range(1, 65535));
      },
      [&](const std::string& config_path) {
        OtterBridgeConfig config = tandem::bridge::load_otter_bridge_config(config_path);
        if (port > 0) config.link.port = static_cast<std::uint16_t>(port);
        return config;
      },
      [](const OtterBridgeConfig& config, const tandem::dds::CommandLine& cli) {
        tandem::bridge::OtterBridge bridge(config);
        return bridge.run(cli.run_for_s);
      });
}
