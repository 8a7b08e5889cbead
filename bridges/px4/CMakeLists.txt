# The PX4 bridge: its core (PX4's messages, DDS types generated from PX4's
# definitions, to and from Tandem's frames and clock; the offboard supervisor;
# the configuration), and the executable that puts it between Tandem's UAV
# topics and PX4's (the Px4Bridge class, which holds the readers and writers).
add_library(tandem_px4_bridge STATIC px4_offboard.cpp px4_bridge_config.cpp)
target_link_libraries(tandem_px4_bridge PUBLIC tandem_msgs tandem_dds Eigen3::Eigen PRIVATE tandem_warnings)

add_executable(px4_bridge px4_bridge_main.cpp px4_bridge.cpp)
target_link_libraries(px4_bridge PRIVATE tandem_px4_bridge tandem_dds spdlog::spdlog tandem_warnings)
