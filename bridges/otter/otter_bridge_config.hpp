// otter_bridge's configuration (config/otter_bridge.yaml): the keys every
// node has (shared/dds/node_runtime.hpp), the link to the Otter's on-board
// system (otter_link.hpp) and what the bridge publishes.
#pragma once

#include <string>

#include "bridges/otter/otter_link.hpp"
#include "shared/dds/node_runtime.hpp"

namespace tandem::bridge {

struct OtterBridgeConfig {
  dds::NodeBasics basics;
  OtterLinkConfig link;          // the "link" section
  double max_state_age_s = 1.0;  // telemetry older than this is not published as the vessel's state
  double loop_period_s = 0.01;   // the bridge's loop: the link is stepped at least this often
  // A ThrusterCommand stamped further ahead of the bridge's clock than this
  // is refused ("future"), as is one older than its own valid_for_s ("stale").
  double max_command_future_s = 1.0;
};

// Throws core::ConfigError naming the file, the key and what was expected.
OtterBridgeConfig load_otter_bridge_config(const std::string& path);

}  // namespace tandem::bridge
