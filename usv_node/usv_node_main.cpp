// usv_node: maps, plans and controls the USV over DDS (usv_node.hpp).
#include "shared/dds/node_runtime.hpp"
#include "usv_node/usv_node.hpp"
#include "usv_node/usv_node_config.hpp"

int main(int argc, char** argv) {
  using tandem::usv::UsvNodeConfig;
  return tandem::dds::node_main<UsvNodeConfig>(
      argc, argv, {"usv_node", "usv_node: maps, plans and controls the USV over DDS", "config/usv_node.yaml"}, {},
      tandem::usv::load_usv_node_config, [](const UsvNodeConfig& config, const tandem::dds::CommandLine& cli) {
        tandem::usv::UsvNode node(config);
        return node.run(cli.run_for_s);
      });
}
