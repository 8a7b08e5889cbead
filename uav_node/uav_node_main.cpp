// uav_node: the flying sensor. Follows the USV from above and turns its
// downward camera into obstacle point sets (uav_node/uav_node.hpp). This
// main only parses the command line and the config, then runs the node.
#include "shared/dds/node_runtime.hpp"
#include "uav_node/uav_node.hpp"
#include "uav_node/uav_node_config.hpp"

int main(int argc, char** argv) {
  using tandem::uav::UavNodeConfig;
  const tandem::dds::NodeMainSpec spec{"uav_node", "uav_node: the UAV as the USV's flying sensor, over DDS",
                                       "config/uav_node.yaml"};
  return tandem::dds::node_main<UavNodeConfig>(argc, argv, spec, {}, tandem::uav::load_uav_node_config,
                                               [](const UavNodeConfig& config, const tandem::dds::CommandLine& cli) {
                                                 tandem::uav::UavNode node(config);
                                                 return node.run(cli.run_for_s);
                                               });
}
