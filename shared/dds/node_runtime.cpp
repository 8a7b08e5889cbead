#include "shared/dds/node_runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "shared/core/shutdown.hpp"

namespace tandem::dds {

const char* to_string(TimeSource source) { return source == TimeSource::kSim ? "sim" : "wall"; }

void read_node_basics(core::ConfigReader& reader, NodeBasics& basics) {
  reader.read("node_name", basics.node_name, core::not_empty());
  reader.read("vehicle_id", basics.vehicle_id, core::not_empty());
  reader.read("heartbeat_period_s", basics.heartbeat_period_s, core::in_range(0.01, 60.0));
  std::string time_source = to_string(basics.time_source);
  reader.read("time_source", time_source, core::one_of({"wall", "sim"}));
  basics.time_source = time_source == "sim" ? TimeSource::kSim : TimeSource::kWall;
  auto dds = reader.section("dds");
  read_dds_config(dds, basics.dds);
  if (basics.heartbeat_period_s >= basics.dds.qos.liveliness_lease_s) {
    reader.fail("heartbeat_period_s", "a period shorter than dds.liveliness_lease_s (" +
                                          std::to_string(basics.dds.qos.liveliness_lease_s) + " s)");
  }
}

void add_common_options(CLI::App& app, CommandLine& cli, const std::string& default_config) {
  cli.config_path = default_config;
  app.add_option("-c,--config", cli.config_path, "YAML configuration file")->capture_default_str();
  app.add_option("-d,--domain", cli.domain_id, "DDS domain id 0..232 (default: TANDEM_DOMAIN_ID, else the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--run-for", cli.run_for_s, "stop after this many seconds (0: run until SIGINT)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", cli.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

void apply_command_line(const CommandLine& cli, NodeBasics& basics) {
  basics.dds.domain_id = domain_id_from_environment(basics.dds.domain_id);
  if (cli.domain_id >= 0) basics.dds.domain_id = cli.domain_id;
}

void setup_logging(const std::string& node_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(node_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

void install_shutdown_handlers() { core::Shutdown::install(); }

int run_guarded(const std::string& node_name, const std::function<int()>& body) {
  try {
    return body();
  } catch (const core::ConfigError& e) {
    std::cerr << node_name << ": configuration error: " << e.what() << "\n";
    return kExitConfig;
  } catch (const DdsError& e) {
    std::cerr << node_name << ": DDS error: " << e.what() << "\n";
    return kExitDds;
  } catch (const std::exception& e) {
    std::cerr << node_name << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace tandem::dds
