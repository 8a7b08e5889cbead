# The Otter bridge: its middleware-free core, the TCP link to the Otter's
# on-board system (otter_link), and the executable that puts it on DDS.
add_library(tandem_otter_bridge STATIC otter_link.cpp otter_bridge_config.cpp)
target_link_libraries(tandem_otter_bridge PUBLIC tandem_core tandem_dds PRIVATE tandem_warnings)

add_executable(otter_bridge otter_bridge_main.cpp)
target_link_libraries(otter_bridge PRIVATE tandem_otter_bridge tandem_dds spdlog::spdlog tandem_warnings)
