// What every node's thin main shares: the common config keys, the common
// command-line options, and error handling that turns a bad config into a
// clear message and a non-zero exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "shared/core/config_reader.hpp"
#include "shared/dds/participant.hpp"

namespace tandem::dds {

// Where a node's time comes from (the key time_source).
enum class TimeSource {
  kWall,  // "wall": the node's own clock, control on timers
  kSim,   // "sim": the mission clock on tandem/clock, control driven by each new vessel state (lockstep)
};
const char* to_string(TimeSource source);

// Keys every node's YAML has at its top level.
struct NodeBasics {
  std::string node_name;                       // DDS participant and NodeStatus name
  std::string vehicle_id;                      // written into every header
  double heartbeat_period_s = 0.5;             // NodeStatus period
  TimeSource time_source = TimeSource::kWall;  // read by usv_node and uav_node
  DdsConfig dds;                               // the "dds" section
};
void read_node_basics(core::ConfigReader& reader, NodeBasics& basics);

struct CommandLine {
  std::string config_path;
  int domain_id = -1;      // -1: from the config / TANDEM_DOMAIN_ID
  double run_for_s = 0.0;  // 0: until SIGINT / SIGTERM
  std::string log_level = "info";
};

// Adds --config, --domain, --run-for and --log-level to `app`.
void add_common_options(CLI::App& app, CommandLine& cli, const std::string& default_config);

// Domain id precedence: --domain, then TANDEM_DOMAIN_ID, then the config file.
void apply_command_line(const CommandLine& cli, NodeBasics& basics);

// Sets up logging for `node_name` at `level` ("trace" .. "off").
void setup_logging(const std::string& node_name, const std::string& level);

// Runs `body` and maps failures to exit codes, printing one clear line:
// 2 for configuration errors, 3 for DDS errors, 1 for anything else.
int run_guarded(const std::string& node_name, const std::function<int()>& body);

enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitConfig = 2, kExitDds = 3 };

// Installs the SIGINT / SIGTERM handlers (core::Shutdown).
void install_shutdown_handlers();

// What a node's main says about itself.
struct NodeMainSpec {
  std::string name;            // the program's name, in error lines
  std::string description;     // the --help text's first line
  std::string default_config;  // --config's default
};

// The whole main of a node: parses the common options (and the node's own,
// added by `add_options`), loads the config with `load`, applies --domain,
// sets up logging and the SIGINT / SIGTERM handlers, then returns `run`'s
// exit code; failures map to exit codes as in run_guarded. `Config` has a
// NodeBasics member `basics`.
template <class Config>
int node_main(int argc, char** argv, const NodeMainSpec& spec, const std::function<void(CLI::App&)>& add_options,
              const std::function<Config(const std::string& config_path)>& load,
              const std::function<int(const Config&, const CommandLine&)>& run) {
  CLI::App app{spec.description};
  CommandLine cli;
  add_common_options(app, cli, spec.default_config);
  if (add_options) add_options(app);
  CLI11_PARSE(app, argc, argv);
  return run_guarded(spec.name, [&] {
    Config config = load(cli.config_path);
    apply_command_line(cli, config.basics);
    setup_logging(config.basics.node_name, cli.log_level);
    install_shutdown_handlers();
    return run(config, cli);
  });
}

}  // namespace tandem::dds
