// sim_node: the world as a DDS participant (sim/sim_node.hpp). This file is
// only its command line: the common options plus --scenario.
#include <string>

#include "shared/dds/node_runtime.hpp"
#include "sim/sim_node.hpp"
#include "sim/sim_node_config.hpp"

int main(int argc, char** argv) {
  using tandem::sim::SimNodeConfig;
  const tandem::dds::NodeMainSpec spec{
      "sim_node", "sim_node: simulates the world (Otter, UAV, camera, range sensor) over DDS", "config/sim_node.yaml"};
  std::string scenario;
  return tandem::dds::node_main<SimNodeConfig>(
      argc, argv, spec,
      [&](CLI::App& app) { app.add_option("-s,--scenario", scenario, "scenario YAML (default: the config's)"); },
      [&](const std::string& config_path) { return tandem::sim::load_sim_node_config(config_path, scenario); },
      [](const SimNodeConfig& config, const tandem::dds::CommandLine& cli) {
        tandem::sim::SimNode node(config);
        return node.run(cli.run_for_s);
      });
}
