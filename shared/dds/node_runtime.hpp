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

// Keys every node's YAML has at its top level.
struct NodeBasics {
  std::string node_name;            // DDS participant and NodeStatus name
  std::string vehicle_id;           // written into every header
  double heartbeat_period_s = 0.5;  // NodeStatus period
  // "wall": the node's own clock, control on timers. "sim": the mission clock
  // on tandem/clock, control driven by each new vessel state (lockstep).
  std::string time_source = "wall";
  DdsConfig dds;                    // the "dds" section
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

}  // namespace tandem::dds
