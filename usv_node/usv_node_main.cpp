// usv_node: maps, plans and controls the USV over DDS (usv_node.hpp).
#include <string>

#include "shared/dds/node_runtime.hpp"
#include "usv_node/usv_node.hpp"
#include "usv_node/usv_node_config.hpp"

int main(int argc, char** argv) {
  using tandem::usv::UsvNodeConfig;
  std::string state_file;
  return tandem::dds::node_main<UsvNodeConfig>(
      argc, argv, {"usv_node", "usv_node: maps, plans and controls the USV over DDS", "config/usv_node.yaml"},
      [&](CLI::App& app) {
        app.add_option("--state-file", state_file,
                       "keep the goal held and the next plan id in this file across restarts (overrides state_file)");
      },
      tandem::usv::load_usv_node_config,
      [&](const UsvNodeConfig& loaded, const tandem::dds::CommandLine& cli) {
        UsvNodeConfig config = loaded;
        if (!state_file.empty()) config.state_file = state_file;
        tandem::usv::UsvNode node(config);
        return node.run(cli.run_for_s);
      });
}
