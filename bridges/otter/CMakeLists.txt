# The Otter bridge: its middleware-free core, the TCP link to the Otter's
# on-board system (otter_link, tandem_core only), and the executable that
# puts it on DDS (its configuration, which holds the node's DDS settings, and
# the OtterBridge class).
add_library(tandem_otter_bridge STATIC otter_link.cpp)
target_link_libraries(tandem_otter_bridge PUBLIC tandem_core PRIVATE tandem_warnings)

add_executable(otter_bridge otter_bridge_main.cpp otter_bridge.cpp otter_bridge_config.cpp)
target_link_libraries(otter_bridge PRIVATE tandem_otter_bridge tandem_dds spdlog::spdlog tandem_warnings)
